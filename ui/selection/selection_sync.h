// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/model/frame_range.h>

#include <QObject>

#include <cstddef>

namespace trajfill::ui {

class CompareView;
class Document;
class FillController;
class GapDock;
class GapTableModel;
class MarkerDock;
class TracePlotWidget;
class View3DDock;

/// Keeps the one selection of the editor (the current marker and the selected gap) the same in
/// the marker list, the gap table, the trace plots, the compare view and the fill controller,
/// whichever of them the user changed it in; walks the gaps for N and P.
class SelectionSync : public QObject
{
    Q_OBJECT
public:
    SelectionSync(Document* document, FillController* fill, MarkerDock* markers, GapDock* gaps, GapTableModel* gapModel,
        TracePlotWidget* plot, CompareView* compare, QObject* parent = nullptr);

    int currentMarker() const { return m_currentMarker; }
    /// Make `marker` current in the list, the gap table and the plots.
    void selectMarker(int marker);
    /// Select a gap (0-based frames) everywhere: previews it at once, zooms to it when it is
    /// out of view or lost in a much wider view.
    void selectGap(std::size_t marker, FrameRange range);
    /// The first interior gap of a physical marker (else of any point, else the first gap).
    /// False when the trial has no gap.
    bool selectFirstGap();
    /// The next (direction > 0) or previous gap of the trial, by marker then frame; end gaps
    /// are passed by unless the setting navigation/skipEndGaps is off.
    void nextGap(int direction);
    /// A fill was applied: keep the filled stretch selected so the user sees the result.
    void keepSelected(std::size_t marker, FrameRange range);
    /// A new trial: forget the old selection and start on core's startMarker().
    void reset();
    /// Keep the 3D view in the selection (a click on a marker selects it everywhere; the
    /// current marker and gap show in 3D, a gap fitted to its frame and trail) and in time
    /// (the plots' cursor and the 3D frame move together).
    void addView3d(View3DDock* view3d);

signals:
    void reported(const QString& message);
    /// The current marker changed (in any view).
    void markerChanged(int marker);
    /// A gap was selected (in any view).
    void gapSelected(std::size_t marker, trajfill::FrameRange range);

private:
    void onMarkerSelected();

    Document* m_document;
    FillController* m_fill;
    MarkerDock* m_markers;
    GapDock* m_gaps;
    TracePlotWidget* m_plot;
    CompareView* m_compare;
    int m_currentMarker = -1;
    bool m_selecting = false; ///< set while this class moves the views, so their echoes are ignored
};

} // namespace trajfill::ui
