// SPDX-License-Identifier: GPL-3.0-or-later
#include "repair/problems_model.h"

#include <QBrush>
#include <QColor>
#include <QStringList>

namespace trajfill::ui {

ProblemsModel::ProblemsModel(QObject* parent)
    : QAbstractTableModel(parent)
{
}

void ProblemsModel::setProblems(std::vector<Problem> problems)
{
    beginResetModel();
    m_problems = std::move(problems);
    endResetModel();
}

void ProblemsModel::clear()
{
    setProblems({});
}

int ProblemsModel::rowCount(const QModelIndex& parent) const
{
    return parent.isValid() ? 0 : static_cast<int>(m_problems.size());
}

int ProblemsModel::columnCount(const QModelIndex& parent) const
{
    return parent.isValid() ? 0 : ColumnCount;
}

QVariant ProblemsModel::data(const QModelIndex& index, int role) const
{
    if (!index.isValid() || index.row() >= rowCount())
        return {};
    const Problem& p = problem(index.row());
    if (role == SortRole) {
        switch (index.column()) {
        case Severity: return -static_cast<int>(p.severity); // errors first in ascending order
        case Frames: return static_cast<qlonglong>(p.frames.begin);
        default: break;
        }
        role = Qt::DisplayRole;
    }
    if (role == Qt::DisplayRole) {
        switch (index.column()) {
        case Severity: return QString::fromLatin1(toString(p.severity));
        case Kind: return QString::fromLatin1(toString(p.kind));
        case Markers: {
            QStringList labels;
            for (const auto& l : p.labels)
                labels << QString::fromStdString(l);
            return labels.join(QStringLiteral(", "));
        }
        case Frames:
            return p.firstFileFrame == p.lastFileFrame
                ? QString::number(p.firstFileFrame)
                : QStringLiteral("%1-%2").arg(p.firstFileFrame).arg(p.lastFileFrame);
        case Reason: return QString::fromStdString(p.reason);
        case Fix: return QString::fromStdString(p.fixText);
        default: return {};
        }
    }
    if (role == Qt::ToolTipRole)
        return QString::fromStdString(p.reason + (p.fixText.empty() ? std::string() : "\nFix: " + p.fixText));
    if (role == Qt::ForegroundRole && index.column() == Severity) {
        switch (p.severity) {
        case trajfill::Severity::Error: return QBrush(QColor(0xb0, 0x1c, 0x1c));
        case trajfill::Severity::Warning: return QBrush(QColor(0x9a, 0x5b, 0x00));
        case trajfill::Severity::Info: return QBrush(QColor(0x35, 0x5c, 0x9a));
        }
    }
    return {};
}

QVariant ProblemsModel::headerData(int section, Qt::Orientation orientation, int role) const
{
    if (orientation != Qt::Horizontal || role != Qt::DisplayRole)
        return {};
    switch (section) {
    case Severity: return tr("Severity");
    case Kind: return tr("Kind");
    case Markers: return tr("Markers");
    case Frames: return tr("Frames");
    case Reason: return tr("Reason");
    case Fix: return tr("Suggested fix");
    default: return {};
    }
}

} // namespace trajfill::ui
