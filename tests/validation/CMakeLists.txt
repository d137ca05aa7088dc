# Physics against references (label: validation).
pdsim_test(test_damper_level validation test_damper_level.cc)
pdsim_test(test_hertz_seed validation test_hertz_seed.cc)
pdsim_test(test_chung_ooi validation test_chung_ooi.cc)
pdsim_test(test_energy validation test_energy.cc)
pdsim_test(test_hard_cases validation test_hard_cases.cc)
pdsim_test(test_float_parity validation test_float_parity.cc)
# The poured packing against the poured-bed density (Visscher & Bolsterli), its determinism.
pdsim_test(test_poured_packing validation test_poured_packing.cc)

# Every physics test runs on every backend present.
foreach(t test_damper_level test_hertz_seed test_chung_ooi test_energy test_hard_cases test_float_parity)
  pdsim_gpu_copy(${t})
endforeach()
