// SPDX-License-Identifier: GPL-3.0-or-later
#include "io/file_dialogs.h"

#include <trajfill/io/formats.h>

#include <QObject>

namespace trajfill::ui {

namespace {

QStringList patterns(const TrialFormat& f)
{
    QStringList p;
    for (const auto& e : f.extensions()) {
        const QString ext = QString::fromStdString(e);
        p << QStringLiteral("*.") + ext;
        if (ext.toUpper() != ext)
            p << QStringLiteral("*.") + ext.toUpper();
    }
    return p;
}

} // namespace

QStringList readablePatterns()
{
    QStringList all;
    for (const auto& f : builtinFormats().formats())
        if (f->canRead())
            for (const QString& p : patterns(*f))
                if (!all.contains(p))
                    all << p;
    return all;
}

QString openFilter()
{
    QStringList filters;
    filters << QObject::tr("All trials (%1)").arg(readablePatterns().join(QLatin1Char(' ')));
    for (const auto& f : builtinFormats().formats())
        if (f->canRead())
            filters << QStringLiteral("%1 (%2)").arg(
                QString::fromStdString(f->displayName()), patterns(*f).join(QLatin1Char(' ')));
    filters << QObject::tr("All files (*)");
    return filters.join(QStringLiteral(";;"));
}

QString saveFilter(const QString& formatId)
{
    const TrialFormat* f = builtinFormats().find(formatId.toStdString());
    if (!f)
        return QObject::tr("All files (*)");
    return QStringLiteral("%1 (%2)").arg(QString::fromStdString(f->displayName()), patterns(*f).join(QLatin1Char(' ')));
}

QString defaultExtension(const QString& formatId)
{
    const TrialFormat* f = builtinFormats().find(formatId.toStdString());
    if (!f || f->extensions().empty())
        return {};
    return QString::fromStdString(f->extensions().front());
}

} // namespace trajfill::ui
