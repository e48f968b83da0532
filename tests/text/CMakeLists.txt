# SPDX-License-Identifier: GPL-3.0-or-later
# Text formats: TRC, Mokka text, Vicon Nexus CSV, numeric CSV, Qualisys QTM TSV, OptiTrack Motive CSV.
add_executable(text_formats_test
  trc_test.cpp mokka_test.cpp nexus_csv_test.cpp csv_test.cpp sniff_test.cpp roundtrip_test.cpp
  qtm_tsv_test.cpp motive_csv_test.cpp
  c3d_crosscheck_test.cpp export_precision_test.cpp export_readback_test.cpp)
target_link_libraries(text_formats_test PRIVATE trajfill_io trajfill_test_support trajfill_warnings GTest::gtest_main)
gtest_discover_tests(text_formats_test DISCOVERY_TIMEOUT 60)

# Peak memory of the text readers, counted by a replaced global operator new (its own binary).
add_executable(text_memory_test memory_test.cpp)
target_link_libraries(text_memory_test PRIVATE trajfill_io trajfill_test_support trajfill_warnings GTest::gtest_main)
gtest_discover_tests(text_memory_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
