# SPDX-License-Identifier: GPL-3.0-or-later
add_executable(check_test check_test.cpp)
target_link_libraries(check_test PRIVATE trajfill_core trajfill_test_support trajfill_warnings GTest::gtest_main)
gtest_discover_tests(check_test TEST_PREFIX "check." DISCOVERY_TIMEOUT 30)

# The detection table of docs/check.md (not a test: prints recall and false problems for the files given).
add_executable(check_accuracy check_accuracy.cpp)
target_link_libraries(check_accuracy PRIVATE trajfill_core trajfill_test_support trajfill_warnings)

# trajfill-cli check, in-process (the command is registered in app/cli/cli.cpp).
add_executable(check_cli_test check_cli_test.cpp)
target_link_libraries(check_cli_test PRIVATE trajfill_cli_lib trajfill_test_support trajfill_warnings GTest::gtest_main)
gtest_discover_tests(check_cli_test TEST_PREFIX "check." DISCOVERY_TIMEOUT 30)
