// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QString>
#include <QStringList>

namespace trajfill::ui {

/// "All trials (*.c3d *.C3D ...);;C3D (*.c3d *.C3D);;..." from the readers in builtinFormats().
QString openFilter();
/// Name filter for one writable format id, e.g. "C3D (*.c3d)".
QString saveFilter(const QString& formatId);
/// The first extension of a format ("c3d", "trc", "txt").
QString defaultExtension(const QString& formatId);
/// Glob patterns of every readable format (for drag and drop and the sample lookup).
QStringList readablePatterns();

} // namespace trajfill::ui
