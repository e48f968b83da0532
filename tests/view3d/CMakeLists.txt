# SPDX-License-Identifier: GPL-3.0-or-later
# The 3D view: plain camera/projection/picking code and the widget and dock with real mouse
# and key events, run offscreen. One ctest entry per binary.
foreach(name camera_test widget_test)
  add_executable(view3d_${name} ${name}.cpp)
  set_target_properties(view3d_${name} PROPERTIES AUTOMOC ON)
  target_include_directories(view3d_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/ui)
  target_link_libraries(view3d_${name} PRIVATE trajfill_ui trajfill_test_support trajfill_warnings Qt6::Test)
  add_test(NAME view3d.${name} COMMAND view3d_${name})
  set_tests_properties(view3d.${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 180)
endforeach()

# The picture in docs/3d-view.md: view3d_screenshot OUT.png [FILE]
add_executable(view3d_screenshot screenshot.cpp)
target_link_libraries(view3d_screenshot PRIVATE trajfill_ui trajfill_test_support trajfill_warnings)

# Frame time of the renderer at 1600x1000 with 200 markers and sticks (not run by ctest).
if(TRAJFILL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(view3d_bench view3d_bench.cpp)
  target_link_libraries(view3d_bench PRIVATE trajfill_ui trajfill_test_support trajfill_warnings benchmark::benchmark)
endif()
