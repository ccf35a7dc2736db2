# Generated code is built here, never committed.
protobuf_generate_cpp(GRAPHPROX_PROTO_SRCS GRAPHPROX_PROTO_HDRS config.proto wire.proto checkpoint.proto)
add_library(graphprox_proto STATIC ${GRAPHPROX_PROTO_SRCS} ${GRAPHPROX_PROTO_HDRS})
target_include_directories(graphprox_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(graphprox_proto PUBLIC protobuf::libprotobuf)
set_target_properties(graphprox_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The DDS envelope (envelope.idl): idlc generates C, compiled once here.
enable_language(C)
idlc_generate(TARGET graphprox_envelope_idl FILES envelope.idl)
add_library(graphprox_envelope STATIC ${CMAKE_CURRENT_BINARY_DIR}/envelope.c)
add_dependencies(graphprox_envelope graphprox_envelope_idl_generate)
target_include_directories(graphprox_envelope PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(graphprox_envelope PUBLIC CycloneDDS::ddsc)
