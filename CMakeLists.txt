# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.25)
project(TrajFill VERSION 0.1.0 LANGUAGES CXX)

option(TRAJFILL_BUILD_UI "Build the Qt6 editor" ON)
option(TRAJFILL_BUILD_TESTS "Build the tests" ON)
option(TRAJFILL_BUILD_BENCH "Build the benchmarks (Google Benchmark)" ON)
option(TRAJFILL_BUILD_FUZZERS "Build libFuzzer targets (clang only)" OFF)
option(TRAJFILL_WERROR "Treat warnings as errors" OFF)
set(TRAJFILL_SANITIZE "" CACHE STRING "Sanitizers, e.g. address;undefined")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

add_library(trajfill_warnings INTERFACE)
target_compile_options(trajfill_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  # GCC 12 reports false -Wrestrict positives inside libstdc++'s std::string at -O2/-O3 (GCC PR 105651).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(TRAJFILL_WERROR)
  target_compile_options(trajfill_warnings INTERFACE -Werror)
endif()
if(TRAJFILL_SANITIZE)
  string(REPLACE ";" "," _san "${TRAJFILL_SANITIZE}")
  add_compile_options(-fsanitize=${_san} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${_san})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
if(TRAJFILL_BUILD_UI)
  # Qt first, with PrintSupport: QCustomPlotQt6's config needs Qt6::PrintSupport but does not find it.
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets PrintSupport Concurrent Test)
  find_package(QCustomPlotQt6 REQUIRED)
endif()

set(TRAJFILL_SAMPLES_DIR "${CMAKE_CURRENT_SOURCE_DIR}/resources/samples")
include(GNUInstallDirs)
include(cmake/TrajFillBuildInfo.cmake)

add_subdirectory(core)
if(TRAJFILL_BUILD_UI)
  add_subdirectory(ui)
  trajfill_build_info_definitions("${CMAKE_CURRENT_SOURCE_DIR}/ui" "${CMAKE_CURRENT_SOURCE_DIR}/ui/dialogs/about_dialog.cpp")
endif()
add_subdirectory(app)
trajfill_build_info_definitions("${CMAKE_CURRENT_SOURCE_DIR}/app" "${CMAKE_CURRENT_SOURCE_DIR}/app/cli/cli.cpp")
# Install rules (cmake --install) and the Debian package (cpack -G DEB).
include(cmake/TrajFillInstall.cmake)
if(TRAJFILL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
