add_executable(model_test gaps_test.cpp patch_test.cpp io_test.cpp fill_linear_test.cpp)
target_link_libraries(model_test PRIVATE trajfill_core trajfill_test_support trajfill_warnings GTest::gtest_main)
gtest_discover_tests(model_test DISCOVERY_TIMEOUT 30)
