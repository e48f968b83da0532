// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "plot/trace_plot_widget.h"
#include "util/background_job.h"

#include <trajfill/model/frame_range.h>

#include <QWidget>

#include <memory>
#include <vector>

class QLabel;
class QPushButton;
class QSpinBox;
class QTableView;

namespace trajfill::ui {

class CompareModel;
class Document;
class FillController;
struct CompareComputed;

/// Compare every fill method on the selected gap: each method's fill as an overlay on the
/// trace plots, and a table with the error each method makes on test gaps of the same length
/// punched into valid stretches of the same marker (core evaluation). The best is pre-selected;
/// Apply commits the chosen row's method through the normal preview/apply path.
class CompareView : public QWidget
{
    Q_OBJECT
public:
    CompareView(Document* document, FillController* fill, QWidget* parent = nullptr);
    ~CompareView() override;
    QSize sizeHint() const override;

    void setActive(bool active);
    bool isActive() const { return m_active; }
    void setGap(int marker, FrameRange gap);
    /// Recompute now (normally done when the gap or the document changes while active).
    void refresh();

    CompareModel* model() const { return m_model; }
    QTableView* table() const { return m_table; }
    const std::vector<TracePlotWidget::Overlay>& overlays() const { return m_overlays; }
    int selectedRow() const;
    void setTestGapCount(int n);
    void setSeed(int seed);
    /// Trials with more samples (frames x markers) than this compare on a worker thread.
    void setAsyncThreshold(std::size_t samples) { m_asyncThreshold = samples; }
    /// True while a comparison runs on a worker.
    bool isComputing() const { return m_job.isRunning(); }

signals:
    void overlaysChanged();
    /// The user asked to apply this method to the gap.
    void applyRequested(const QString& methodId);

private:
    void showComparison(CompareComputed c);

    Document* m_document;
    FillController* m_fill;
    CompareModel* m_model;
    QTableView* m_table;
    QLabel* m_info;
    QSpinBox* m_count;
    QSpinBox* m_seed;
    QPushButton* m_apply;
    bool m_active = false;
    std::size_t m_asyncThreshold = 250000;
    int m_marker = -1;
    FrameRange m_gap;
    std::vector<TracePlotWidget::Overlay> m_overlays;
    BackgroundJob<std::shared_ptr<CompareComputed>> m_job { this };
};

} // namespace trajfill::ui
