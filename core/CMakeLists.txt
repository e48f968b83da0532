# SPDX-License-Identifier: GPL-3.0-or-later
# The Qt-free core, split by area so each builds and tests on its own.
function(trajfill_core_lib name)
  cmake_parse_arguments(A "" "" "DIRS;DEPS" ${ARGN})
  set(srcs)
  foreach(d IN LISTS A_DIRS)
    file(GLOB _s CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${d}/*.cpp)
    list(APPEND srcs ${_s})
  endforeach()
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_features(${name} PUBLIC cxx_std_20)
  target_link_libraries(${name} PUBLIC ${A_DEPS} PRIVATE trajfill_warnings)
endfunction()

trajfill_core_lib(trajfill_model DIRS model gaps)
trajfill_core_lib(trajfill_c3d DIRS io/c3d DEPS trajfill_model)
trajfill_core_lib(trajfill_text DIRS io/text DEPS trajfill_model)
trajfill_core_lib(trajfill_io DIRS io DEPS trajfill_c3d trajfill_text)
trajfill_core_lib(trajfill_fill DIRS fill eval DEPS trajfill_model Eigen3::Eigen)

add_library(trajfill_core INTERFACE)
target_link_libraries(trajfill_core INTERFACE trajfill_io trajfill_fill)
