# SPDX-License-Identifier: GPL-3.0-or-later
file(GLOB_RECURSE TRAJFILL_UI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_library(trajfill_ui STATIC ${TRAJFILL_UI_SOURCES})
set_target_properties(trajfill_ui PROPERTIES AUTOMOC ON)
target_include_directories(trajfill_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(trajfill_ui PUBLIC QCUSTOMPLOT_USE_LIBRARY)
# No implicit const char* -> QString in the editor: every string is QStringLiteral, tr() or
# QLatin1String, so encodings are explicit and translations are not missed.
target_compile_definitions(trajfill_ui PRIVATE QT_NO_CAST_FROM_ASCII)
target_link_libraries(trajfill_ui PUBLIC trajfill_core Qt6::Widgets Qt6::PrintSupport Qt6::Concurrent
  QCustomPlotQt6::QCustomPlotQt6 PRIVATE trajfill_warnings)
# The editor looks for the bundled sample trial here (and next to the executable).
target_compile_definitions(trajfill_ui PRIVATE TRAJFILL_SAMPLES_DIR="${TRAJFILL_SAMPLES_DIR}")
