# SPDX-License-Identifier: GPL-3.0-or-later
add_executable(cli_test cli_test.cpp)
target_link_libraries(cli_test PRIVATE trajfill_cli_lib trajfill_core trajfill_test_support trajfill_warnings GTest::gtest_main)
gtest_discover_tests(cli_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)
# The signal tests run the real executable (a kill during a write must leave no temporary file).
add_dependencies(cli_test trajfill-cli)
target_compile_definitions(cli_test PRIVATE TRAJFILL_CLI_EXE="$<TARGET_FILE:trajfill-cli>")
# trajfill-cli edit, run as the real executable (tests/cli/edit_cli_test.cpp).
add_executable(edit_cli_test edit_cli_test.cpp)
target_link_libraries(edit_cli_test PRIVATE trajfill_core trajfill_test_support trajfill_warnings GTest::gtest_main)
add_dependencies(edit_cli_test trajfill-cli)
target_compile_definitions(edit_cli_test PRIVATE TRAJFILL_CLI_EXE="$<TARGET_FILE:trajfill-cli>")
gtest_discover_tests(edit_cli_test TEST_PREFIX "edit." DISCOVERY_TIMEOUT 30)
# trajfill-cli batch and batch-report in-process, on a study folder made in the test.
add_executable(batch_cli_test batch_cli_test.cpp)
target_link_libraries(batch_cli_test PRIVATE trajfill_cli_lib trajfill_core trajfill_test_support trajfill_warnings GTest::gtest_main)
gtest_discover_tests(batch_cli_test DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)
# The README's GNU parallel recipe, run as written (tests/cli/parallel_recipe_test.sh).
add_test(NAME cli.ParallelRecipeFromTheReadme
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/parallel_recipe_test.sh ${PROJECT_SOURCE_DIR}/README.md
          $<TARGET_FILE_DIR:trajfill-cli> ${TRAJFILL_TEST_DATA_DIR}/c3d)
set_tests_properties(cli.ParallelRecipeFromTheReadme PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
