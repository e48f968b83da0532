# SPDX-License-Identifier: GPL-3.0-or-later
add_executable(fill_test
  fill_contract_test.cpp
  fill_exactness_test.cpp
  fill_inter_marker_test.cpp
  batch_fill_test.cpp
  suspect_test.cpp
  evaluation_test.cpp
  fill_v2_methods_test.cpp
  param_locale_test.cpp
  fill_real_data_test.cpp
  roles_test.cpp
  fill_engine_v2_test.cpp
  evaluation_csv_test.cpp
  param_validation_test.cpp)
target_link_libraries(fill_test PRIVATE trajfill_core trajfill_test_support trajfill_warnings GTest::gtest_main)
gtest_discover_tests(fill_test DISCOVERY_TIMEOUT 30)
