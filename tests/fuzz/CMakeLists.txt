# libFuzzer targets, one per reader, plus fuzz_fill (read with any reader, fill every gap) and
# fuzz_roundtrip (read, fill, write every format, read back, compare): scripts/fuzz.sh builds and
# runs them all (cmake --preset fuzz; e.g. ./build/fuzz/tests/fuzz/fuzz_c3d -max_total_time=600 corpus-dir tests/data/c3d).
# Inputs that once crashed a target live in tests/data/fuzz-regressions/<format or fill or roundtrip>/
# and are replayed by the normal test suite (tests/fuzz/regressions_test.cpp), fuzzers or not.
if(TRAJFILL_BUILD_FUZZERS)
  foreach(fmt c3d trc mokka nexus-csv csv qtm-tsv motive-csv)
    string(REPLACE "-" "_" tgt "fuzz_${fmt}")
    add_executable(${tgt} fuzz_reader.cpp)
    target_compile_definitions(${tgt} PRIVATE TRAJFILL_FUZZ_FORMAT="${fmt}")
    target_compile_options(${tgt} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${tgt} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${tgt} PRIVATE trajfill_core)
  endforeach()
  foreach(tgt fuzz_fill fuzz_roundtrip)
    add_executable(${tgt} ${tgt}.cpp)
    target_compile_options(${tgt} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${tgt} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${tgt} PRIVATE trajfill_core)
  endforeach()
  add_custom_target(fuzz_targets DEPENDS fuzz_c3d fuzz_trc fuzz_mokka fuzz_nexus_csv fuzz_csv fuzz_qtm_tsv fuzz_motive_csv
    fuzz_fill fuzz_roundtrip)
endif()
add_executable(fuzz_regressions_test regressions_test.cpp)
target_link_libraries(fuzz_regressions_test PRIVATE trajfill_core trajfill_test_support GTest::gtest_main)
gtest_discover_tests(fuzz_regressions_test DISCOVERY_TIMEOUT 30)
