# pdsim_transport: protobuf messages over Cyclone DDS (docs/protocol.md).
find_package(CycloneDDS REQUIRED)

# The envelope type, compiled by idlc into the build tree (Debian ships idlc as a program in
# cyclonedds-tools, not as an imported target).
find_program(PDSIM_IDLC idlc REQUIRED)
set(PDSIM_ENVELOPE_IDL ${CMAKE_CURRENT_SOURCE_DIR}/envelope.idl)
set(PDSIM_ENVELOPE_GEN ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${PDSIM_ENVELOPE_GEN}/envelope.c ${PDSIM_ENVELOPE_GEN}/envelope.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PDSIM_ENVELOPE_GEN}
  COMMAND ${PDSIM_IDLC} -o ${PDSIM_ENVELOPE_GEN} ${PDSIM_ENVELOPE_IDL}
  DEPENDS ${PDSIM_ENVELOPE_IDL}
  COMMENT "idlc: envelope.idl"
  VERBATIM)

# Generated C: compiled on its own, without the project's warnings-as-errors.
add_library(pdsim_envelope STATIC ${PDSIM_ENVELOPE_GEN}/envelope.c ${PDSIM_ENVELOPE_GEN}/envelope.h)
target_include_directories(pdsim_envelope PUBLIC ${PDSIM_ENVELOPE_GEN})
target_link_libraries(pdsim_envelope PUBLIC CycloneDDS::ddsc)
set_target_properties(pdsim_envelope PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(pdsim_transport STATIC
  dds_config.cc
  envelope_mac.cc
  envelope_reader.cc
  envelope_writer.cc
  errors.cc
  loopback_bind.cc
  participant.cc
  peer_check.cc
  qos_table.cc
  run_secret.cc)
target_include_directories(pdsim_transport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pdsim_transport
  PUBLIC pdsim_messages CycloneDDS::ddsc spdlog::spdlog
  PRIVATE pdsim_envelope OpenSSL::Crypto pdsim_warnings)
target_compile_definitions(pdsim_transport PRIVATE PDSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(pdsim_transport PROPERTIES POSITION_INDEPENDENT_CODE ON)
