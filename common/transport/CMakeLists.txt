# The DDS transport (Cyclone DDS C API): one node per process, typed writers
# and readers of the wire messages, receive-side checks. Its settings are
# common/transport_settings (no DDS there). No LibTorch.
graphprox_library(graphprox_transport
  SOURCES dds_domain.cc dds_error.cc dds_node.cc drop_reason.cc envelope_decoder.cc envelope_validator.cc
          node_core.cc participant_qos.cc reader.cc receive_counters.cc stop_signals.cc topics.cc
          writer.cc
  DEPS graphprox_transport_settings graphprox_envelope graphprox_proto graphprox_util
       CycloneDDS::ddsc)

# Cyclone's DDS Security plugins: Debian keeps them in a private folder that
# dlopen does not search, so participants name them by full path.
find_library(GRAPHPROX_DDS_SECURITY_AUTH NAMES dds_security_auth
  PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian PATH_SUFFIXES libddsc0debian)
set(security_plugin_dir "")
if(GRAPHPROX_DDS_SECURITY_AUTH)
  get_filename_component(security_plugin_dir "${GRAPHPROX_DDS_SECURITY_AUTH}" DIRECTORY)
endif()
set_source_files_properties(participant_qos.cc PROPERTIES
  COMPILE_DEFINITIONS "GRAPHPROX_DDS_SECURITY_PLUGIN_DIR=\"${security_plugin_dir}\"")
