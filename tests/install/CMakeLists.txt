# SPDX-License-Identifier: GPL-3.0-or-later
# What `cmake --install` of this build puts under a prefix (tests/install/install_test.cpp). It installs the
# built programs, so it runs after a full build (ctest after cmake --build, as scripts/test.sh does).
add_executable(install_test install_test.cpp)
target_link_libraries(install_test PRIVATE trajfill_cli_lib trajfill_core trajfill_test_support trajfill_warnings GTest::gtest_main)
if(TRAJFILL_BUILD_UI)
  set(_has_ui true)
else()
  set(_has_ui false)
endif()
target_compile_definitions(install_test PRIVATE TRAJFILL_CMAKE_COMMAND="${CMAKE_COMMAND}"
  TRAJFILL_BUILD_DIR="${PROJECT_BINARY_DIR}" TRAJFILL_PROJECT_VERSION="${PROJECT_VERSION}"
  TRAJFILL_INSTALL_HAS_UI=${_has_ui})
add_dependencies(install_test trajfill-cli)
if(TRAJFILL_BUILD_UI)
  add_dependencies(install_test trajfill)
endif()
# One process, so the programs (over 100 MB each with debug info) are installed once.
add_test(NAME install.install_test COMMAND install_test)
set_tests_properties(install.install_test PROPERTIES TIMEOUT 300)

# The shared-mime-info magic, through Qt's MIME database: real C3D and TRC files told by their content alone.
if(TRAJFILL_BUILD_UI)
  add_executable(install_mime_test mime_magic_test.cpp)
  target_link_libraries(install_mime_test PRIVATE trajfill_core trajfill_test_support trajfill_warnings Qt6::Core
    GTest::gtest)
  target_compile_definitions(install_mime_test PRIVATE
    TRAJFILL_MIME_XML="${PROJECT_SOURCE_DIR}/resources/mime/trajfill.xml")
  gtest_discover_tests(install_mime_test TEST_PREFIX "install." DISCOVERY_TIMEOUT 30)
endif()
