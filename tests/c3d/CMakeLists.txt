# SPDX-License-Identifier: GPL-3.0-or-later
# C3D reader/writer tests: committed real files (tests/data/c3d), round trips, damage, provenance.
file(GLOB _c3d_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src IN LISTS _c3d_tests)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE trajfill_core trajfill_test_support trajfill_warnings GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endforeach()
