# SPDX-License-Identifier: GPL-3.0-or-later
# The commit the programs are built from, for the editor's About dialog: `git describe --always --dirty`
# of the source tree at configure time, "unknown" without git or outside a checkout.
set(TRAJFILL_GIT_COMMIT "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND "${GIT_EXECUTABLE}" describe --always --dirty
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
    OUTPUT_VARIABLE _trajfill_describe OUTPUT_STRIP_TRAILING_WHITESPACE
    RESULT_VARIABLE _trajfill_describe_rc ERROR_QUIET)
  if(_trajfill_describe_rc EQUAL 0 AND NOT _trajfill_describe STREQUAL "")
    set(TRAJFILL_GIT_COMMIT "${_trajfill_describe}")
  endif()
endif()
message(STATUS "TrajFill ${PROJECT_VERSION}, commit ${TRAJFILL_GIT_COMMIT}")

# Only the files that show the commit get it as a definition, so a new commit recompiles them
# and nothing else. Call after the directory holding SOURCE's target was added.
function(trajfill_build_info_definitions directory source)
  set_source_files_properties("${source}" DIRECTORY "${directory}" PROPERTIES
    COMPILE_DEFINITIONS "TRAJFILL_VERSION=\"${PROJECT_VERSION}\";TRAJFILL_GIT_COMMIT=\"${TRAJFILL_GIT_COMMIT}\"")
endfunction()
