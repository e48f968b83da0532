// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/model/frame_range.h>

#include <QAbstractTableModel>

#include <vector>

namespace trajfill::ui {

class Document;

/// Gaps of one marker (or of all markers): open gaps as found now, stretches filled by a
/// recorded fill, and refusals. Frames are shown in the file's numbering, inclusive.
class GapTableModel : public QAbstractTableModel
{
    Q_OBJECT
public:
    enum Column { Marker, First, Last, Frames, Milliseconds, Status, ColumnCount };
    enum class State { Open, Filled, Refused };
    static constexpr int SortRole = Qt::UserRole + 1;

    struct Row
    {
        std::size_t marker = 0;
        FrameRange range;
        State state = State::Open;
        QString detail; ///< method (filled) or reason (refused)
        bool atStart = false;
        bool atEnd = false;
        /// Open interior gap whose edges look discontinuous (checkGapEdges, trajfill/fill/suspect.h):
        /// the reason; batch fill leaves it. Empty otherwise.
        QString suspect;
    };

    explicit GapTableModel(Document* document, QObject* parent = nullptr);

    /// Show the gaps of this marker only, or of every marker when marker < 0.
    void setMarker(int marker);
    int marker() const { return m_marker; }

    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
    QVariant headerData(int section, Qt::Orientation orientation, int role = Qt::DisplayRole) const override;

    const Row& row(int r) const { return m_rows[static_cast<std::size_t>(r)]; }
    /// The row of this gap, or -1.
    int findRow(std::size_t marker, FrameRange range) const;
    /// What an empty table means ("LANK has no gaps.", "The trial has no gaps."); empty when
    /// there are rows or no trial.
    QString emptyText() const;

signals:
    /// After a rebuild (rows may have moved): views re-select by gap.
    void rebuilt();

private:
    void rebuild();

    Document* m_document;
    int m_marker = -1;
    std::vector<Row> m_rows;
};

} // namespace trajfill::ui
