// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/gaps/gaps.h>
#include <trajfill/model/point_role.h>

#include <QAbstractTableModel>
#include <QString>

#include <vector>

namespace trajfill::ui {

class Document;

/// One row per marker: label, gap count, missing %, longest gap, filled, role. Numbers are
/// recomputed for one row when its trajectory changes. SortRole gives numbers for sorting.
/// The Role column is empty for physical markers (the common case stays quiet) and names the
/// role of other points (toString(PointRole)) and the user's donor override, if any.
class MarkerListModel : public QAbstractTableModel
{
    Q_OBJECT
public:
    enum Column { Label, Gaps, Missing, Longest, Filled, Role, ColumnCount };
    static constexpr int SortRole = Qt::UserRole + 1;
    static constexpr int MarkerIndexRole = Qt::UserRole + 2;

    explicit MarkerListModel(Document* document, QObject* parent = nullptr);

    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
    QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;

    const GapSummary& summary(int row) const { return m_rows[static_cast<std::size_t>(row)].summary; }
    bool filled(int row) const { return m_rows[static_cast<std::size_t>(row)].filledSamples > 0; }
    PointRole role(int row) const { return m_rows[static_cast<std::size_t>(row)].role; }
    /// The Role column's text: "" for a plain marker, else e.g. "virtual", "virtual, donor".
    static QString roleText(PointRole role, DonorUse use);
    /// One sentence on what the point is and whether fills use it as a donor.
    static QString roleToolTip(PointRole role, DonorUse use);

private:
    struct Row
    {
        GapSummary summary;
        std::size_t filledSamples = 0;
        PointRole role = PointRole::Marker;
        DonorUse donorUse = DonorUse::ByRole;
    };
    void reset();
    void refreshRow(int marker);
    Row computeRow(std::size_t marker) const;

    Document* m_document;
    std::vector<Row> m_rows;
};

} // namespace trajfill::ui
