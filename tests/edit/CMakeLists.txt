# SPDX-License-Identifier: GPL-3.0-or-later
# The repair edits (trajfill/edit): sample edits, structural edits, the zero-lag Butterworth.
add_executable(edit_test edit_test.cpp butterworth_test.cpp)
target_link_libraries(edit_test PRIVATE trajfill_core trajfill_test_support trajfill_warnings GTest::gtest_main)
gtest_discover_tests(edit_test TEST_PREFIX "edit." DISCOVERY_TIMEOUT 30)
