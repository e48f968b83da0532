// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QAbstractTableModel>
#include <QColor>
#include <QString>

#include <vector>

namespace trajfill::ui {

/// One row per fill method for the selected gap: its punched-gap error on the same marker
/// (mean / max mm, edge jump) and whether it fills this gap or why it refuses.
class CompareModel : public QAbstractTableModel
{
    Q_OBJECT
public:
    enum Column { Method, Mean, Max, EdgeJump, Tested, Status, ColumnCount };
    static constexpr int SortRole = Qt::UserRole + 1;

    struct Row
    {
        QString id;
        QString name;
        QColor color;
        Qt::PenStyle dash = Qt::SolidLine; ///< with color: the method's look in every view (MethodPalette)
        bool fills = false; ///< fills the selected gap
        QString refusal; ///< why not, when !fills
        bool evaluated = false; ///< punched-gap numbers available
        double meanMm = 0.0, maxMm = 0.0, edgeJumpMm = 0.0;
        int gaps = 0, failures = 0;
        QString evalNote; ///< e.g. no complete stretch long enough
    };

    explicit CompareModel(QObject* parent = nullptr);

    void setRows(std::vector<Row> rows);
    const Row& row(int r) const { return m_rows[static_cast<std::size_t>(r)]; }
    /// The row with the lowest mean error among the methods that fill the gap; a method that
    /// refused some test gaps is best only when no method filled them all. -1 if none.
    int bestRow() const;

    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
    QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;

private:
    std::vector<Row> m_rows;
};

} // namespace trajfill::ui
