# SPDX-License-Identifier: GPL-3.0-or-later
add_executable(scene_test marker_set_test.cpp vertical_axis_test.cpp)
target_link_libraries(scene_test PRIVATE trajfill_core trajfill_test_support trajfill_warnings GTest::gtest_main)
gtest_discover_tests(scene_test TEST_PREFIX "scene." DISCOVERY_TIMEOUT 30)
