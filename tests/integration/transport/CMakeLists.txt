# Transport integration tests: real DDS participants over the loopback config, in one process
# and across processes (the peer program below). Every test is bounded by a CTest TIMEOUT.
add_executable(pdsim-transport-peer transport_peer.cc)
target_link_libraries(pdsim-transport-peer PRIVATE pdsim_transport pdsim_warnings)

# pdsim_transport_test(NAME SOURCES...)
function(pdsim_transport_test name)
  add_executable(${name} ${ARGN} test_messages.cc test_support.cc)
  target_link_libraries(${name} PRIVATE pdsim_transport pdsim_process GTest::gtest GTest::gtest_main
                                        pdsim_envelope pdsim_warnings)
  target_compile_definitions(${name} PRIVATE
    PDSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PDSIM_TRANSPORT_PEER="$<TARGET_FILE:pdsim-transport-peer>")
  add_dependencies(${name} pdsim-transport-peer)
  gtest_discover_tests(${name} PROPERTIES LABELS integration TIMEOUT 60 DISCOVERY_TIMEOUT 60)
endfunction()

pdsim_transport_test(transport_config_test dds_config_test.cc)
pdsim_transport_test(transport_roundtrip_test roundtrip_test.cc)
pdsim_transport_test(transport_isolation_test isolation_test.cc)
pdsim_transport_test(transport_qos_test qos_test.cc)
pdsim_transport_test(transport_liveliness_test liveliness_test.cc)
pdsim_transport_test(transport_authenticity_test authenticity_test.cc)
