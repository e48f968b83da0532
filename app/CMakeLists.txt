# SPDX-License-Identifier: GPL-3.0-or-later
file(GLOB TRAJFILL_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
# The command implementations live in a library so tests can call them in-process.
add_library(trajfill_cli_lib STATIC ${TRAJFILL_CLI_SOURCES})
target_include_directories(trajfill_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
# Fill policies and batch reports are JSON (Debian's nlohmann-json3-dev, header only).
find_package(nlohmann_json 3.10 REQUIRED)
target_link_libraries(trajfill_cli_lib PUBLIC trajfill_core PRIVATE trajfill_warnings nlohmann_json::nlohmann_json)
target_compile_definitions(trajfill_cli_lib PRIVATE TRAJFILL_VERSION="${PROJECT_VERSION}"
  TRAJFILL_SAMPLES_DIR="${TRAJFILL_SAMPLES_DIR}")

add_executable(trajfill-cli ${CMAKE_CURRENT_SOURCE_DIR}/cli_main.cpp)
target_link_libraries(trajfill-cli PRIVATE trajfill_cli_lib trajfill_warnings)

if(TRAJFILL_BUILD_UI)
  file(GLOB TRAJFILL_EDITOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/editor/*.cpp)
  add_executable(trajfill ${TRAJFILL_EDITOR_SOURCES})
  target_link_libraries(trajfill PRIVATE trajfill_ui trajfill_warnings)
  target_compile_definitions(trajfill PRIVATE TRAJFILL_SAMPLES_DIR="${TRAJFILL_SAMPLES_DIR}" QT_NO_CAST_FROM_ASCII)
endif()

install(TARGETS trajfill-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TRAJFILL_BUILD_UI)
  install(TARGETS trajfill RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
