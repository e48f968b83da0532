# SPDX-License-Identifier: GPL-3.0-or-later
# Each area keeps its tests in its own folder with its own CMakeLists.txt.
set(TRAJFILL_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")
get_filename_component(TRAJFILL_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

add_library(trajfill_test_support INTERFACE)
target_include_directories(trajfill_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(trajfill_test_support INTERFACE
  TRAJFILL_TEST_DATA_DIR="${TRAJFILL_TEST_DATA_DIR}"
  TRAJFILL_SHARED_DATA_DIR="${TRAJFILL_SHARED_DATA_DIR}"
  TRAJFILL_SAMPLES_DIR="${TRAJFILL_SAMPLES_DIR}")

foreach(area model c3d text fill scene check edit cli corpus ui view3d bench fuzz install)
  if((area STREQUAL "ui" OR area STREQUAL "view3d") AND NOT TRAJFILL_BUILD_UI)
    continue()
  endif()
  # A developer can leave areas out of a build (-DTRAJFILL_SKIP_TEST_AREAS="view3d;bench").
  if(area IN_LIST TRAJFILL_SKIP_TEST_AREAS)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
