# Generated code is built here, never committed.
protobuf_generate_cpp(GRAPHPROX_PROTO_SRCS GRAPHPROX_PROTO_HDRS graphprox.proto)
add_library(graphprox_proto STATIC ${GRAPHPROX_PROTO_SRCS} ${GRAPHPROX_PROTO_HDRS})
target_include_directories(graphprox_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(graphprox_proto PUBLIC protobuf::libprotobuf)
set_target_properties(graphprox_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
