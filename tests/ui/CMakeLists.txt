# SPDX-License-Identifier: GPL-3.0-or-later
# QtTest binaries for the editor, run offscreen. One ctest entry per binary.
foreach(name models_test undo_test main_window_test compare_test trial_compare_test auto_preview_test plot_test recovery_test repair_test about_test)
  add_executable(ui_${name} ${name}.cpp)
  set_target_properties(ui_${name} PROPERTIES AUTOMOC ON)
  target_link_libraries(ui_${name} PRIVATE trajfill_ui trajfill_test_support trajfill_warnings Qt6::Test)
  add_test(NAME ui.${name} COMMAND ui_${name})
  set_tests_properties(ui.${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 180)
endforeach()
# Help > About TrajFill checks the version and that the commit shown is one of the source tree's.
target_compile_definitions(ui_about_test PRIVATE TRAJFILL_PROJECT_VERSION="${PROJECT_VERSION}"
  TRAJFILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
