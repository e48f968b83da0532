# SPDX-License-Identifier: GPL-3.0-or-later
# What `cmake --install` puts under the prefix besides the two programs (app/CMakeLists.txt), and the
# Debian package CPack makes of it (`cpack -G DEB` in the build directory; scripts/package.sh checks it).
include(GNUInstallDirs)

set(TRAJFILL_APP_ID "io.github.trajfill.TrajFill")
set(TRAJFILL_HOMEPAGE "https://github.com/trajfill/trajfill" CACHE STRING "Homepage named in the Debian package")
set(TRAJFILL_MAINTAINER "TrajFill maintainers <maintainers@users.noreply.trajfill.example>"
  CACHE STRING "Maintainer named in the Debian package")
set(_res "${PROJECT_SOURCE_DIR}/resources")

# Man pages, with the version filled in.
foreach(page trajfill trajfill-cli)
  configure_file("${_res}/man/${page}.1.in" "${PROJECT_BINARY_DIR}/man/${page}.1" @ONLY)
endforeach()

# Desktop entry, icons and the C3D/TRC MIME types: file managers open C3D and TRC files with the editor.
if(TRAJFILL_BUILD_UI)
  install(FILES "${_res}/desktop/${TRAJFILL_APP_ID}.desktop" DESTINATION "${CMAKE_INSTALL_DATADIR}/applications")
  install(FILES "${_res}/icons/${TRAJFILL_APP_ID}.svg" DESTINATION "${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps")
  foreach(size 16 22 24 32 48 64 128 256)
    install(FILES "${_res}/icons/hicolor/${size}x${size}/apps/${TRAJFILL_APP_ID}.png"
      DESTINATION "${CMAKE_INSTALL_DATADIR}/icons/hicolor/${size}x${size}/apps")
  endforeach()
  install(FILES "${PROJECT_BINARY_DIR}/man/trajfill.1" DESTINATION "${CMAKE_INSTALL_MANDIR}/man1")
endif()
install(FILES "${_res}/mime/trajfill.xml" DESTINATION "${CMAKE_INSTALL_DATADIR}/mime/packages")
install(FILES "${PROJECT_BINARY_DIR}/man/trajfill-cli.1" DESTINATION "${CMAKE_INSTALL_MANDIR}/man1")

# The licence and the sample trials (with their provenance and licences) in share/trajfill, where the
# programs look for the samples first (<exe dir>/../share/trajfill/samples); Debian's copyright file.
install(FILES "${PROJECT_SOURCE_DIR}/LICENSE" DESTINATION "${CMAKE_INSTALL_DATADIR}/trajfill")
install(DIRECTORY "${_res}/samples" DESTINATION "${CMAKE_INSTALL_DATADIR}/trajfill")
install(FILES "${_res}/debian/copyright" DESTINATION "${CMAKE_INSTALL_DATADIR}/doc/trajfill")

# ---- Debian package ----------------------------------------------------------------------------
set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "trajfill")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_VENDOR "TrajFill")
set(CPACK_PACKAGE_CONTACT "${TRAJFILL_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "gap filling for motion-capture marker trajectories")
set(CPACK_PACKAGE_HOMEPAGE_URL "${TRAJFILL_HOMEPAGE}")
set(CPACK_RESOURCE_FILE_LICENSE "${PROJECT_SOURCE_DIR}/LICENSE")
set(CPACK_PACKAGE_DIRECTORY "${PROJECT_BINARY_DIR}")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME "DEB-DEFAULT") # trajfill_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${TRAJFILL_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_PRIORITY "optional")
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "${TRAJFILL_HOMEPAGE}")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Debian keeps the licence in share/doc/<package>/copyright; the control file has no licence field.
# The long description, wrapped for dpkg (CPack indents each line; an empty line becomes " .").
set(CPACK_PACKAGE_DESCRIPTION "TrajFill fills gaps in 3D motion-capture marker trajectories read from C3D,
TRC, Mokka text and CSV files. The editor (trajfill) shows every marker and
gap, previews each fill over the measured trajectory with undo, compares the
fill methods on the trial itself and checks trials for spikes, swaps and
drifts. The command-line tool (trajfill-cli) fills, checks, edits and
evaluates trials in scripts and cleans whole studies in batch.")
include(CPack)
