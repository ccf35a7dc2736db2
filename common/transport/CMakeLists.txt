# The DDS transport (Cyclone DDS C API): one node per process, typed writers
# and readers of the wire messages, receive-side checks. No LibTorch.
graphprox_library(graphprox_transport
  SOURCES dds_domain.cc dds_error.cc dds_node.cc envelope_decoder.cc envelope_validator.cc
          node_core.cc reader.cc receive_counters.cc stop_signals.cc topics.cc transport_settings.cc
          writer.cc
  DEPS graphprox_envelope graphprox_proto graphprox_util CycloneDDS::ddsc)
