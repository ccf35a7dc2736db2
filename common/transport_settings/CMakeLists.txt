# What the transport is told, without DDS: domain, partition, queue depths,
# size limits, the DDS Security files and the environment overrides. The
# config loader fills it; common/transport turns it into QoS and a participant.
graphprox_library(graphprox_transport_settings
  SOURCES security_settings.cc transport_settings.cc
  DEPS graphprox_proto graphprox_util)
