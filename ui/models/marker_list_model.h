// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/gaps/gaps.h>

#include <QAbstractTableModel>

#include <vector>

namespace trajfill::ui {

class Document;

/// One row per marker: label, gap count, missing %, longest gap, filled. Numbers are
/// recomputed for one row when its trajectory changes. SortRole gives numbers for sorting.
class MarkerListModel : public QAbstractTableModel
{
    Q_OBJECT
public:
    enum Column { Label, Gaps, Missing, Longest, Filled, ColumnCount };
    static constexpr int SortRole = Qt::UserRole + 1;
    static constexpr int MarkerIndexRole = Qt::UserRole + 2;

    explicit MarkerListModel(Document* document, QObject* parent = nullptr);

    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
    QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;

    const GapSummary& summary(int row) const { return m_rows[static_cast<std::size_t>(row)].summary; }
    bool filled(int row) const { return m_rows[static_cast<std::size_t>(row)].filledSamples > 0; }

private:
    struct Row
    {
        GapSummary summary;
        std::size_t filledSamples = 0;
        bool modelOutput = false; ///< a computed point (angle, bone, centre of mass), not a marker
    };
    void reset();
    void refreshRow(int marker);
    Row computeRow(std::size_t marker) const;

    Document* m_document;
    std::vector<Row> m_rows;
};

} // namespace trajfill::ui
