// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "style/method_palette.h"
#include "util/background_job.h"

#include <trajfill/eval/evaluation.h>

#include <QDialog>

#include <memory>
#include <optional>

class QComboBox;
class QCustomPlot;
class QLabel;
class QLineEdit;
class QListWidget;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableView;

namespace trajfill::ui {

class Document;
class EvalTableModel;

/// Evaluation mode: punch test gaps of chosen lengths into complete stretches of chosen markers,
/// fill them with chosen methods (core evaluateFillMethods, on a worker thread with progress and
/// cancel) and show the paper's Table 1 (markers x methods), error against gap length per method,
/// and any punched gap with the truth (green) and the fill (red). Works on a snapshot: the
/// document is never touched.
class EvaluationWindow : public QDialog
{
    Q_OBJECT
public:
    EvaluationWindow(Document* document, QWidget* parent = nullptr);
    ~EvaluationWindow() override;

    /// Configure without the form (tests, screenshots). Empty lists keep the form's choice, and so
    /// do gaps, seed or simultaneous below their ranges (0 / -1 / 0).
    void configure(const std::vector<std::string>& markers, const std::vector<std::int64_t>& lengths, int gaps,
        int seed, const std::vector<std::string>& methods, int simultaneous = 0);
    EvalConfig config() const;
    /// Start the evaluation on a worker; finished() follows.
    void run();
    void cancel();
    bool isRunning() const;

    EvalTableModel* model() const { return m_model; }
    const EvalReport* report() const { return m_report.get(); }
    QString status() const;
    /// Show punched gap `k` of the marker row / method column of the table.
    void showGap(int row, int column, int k);
    /// Show the table for this gap length (one of the evaluated lengths) and select a cell.
    void selectCell(std::int64_t gapLength, int row, int column);
    int errorGraphCount() const;
    /// The colour and dash style of error graph `i` (method i of the report).
    MethodStyle errorGraphStyle(int i) const;
    QTableView* table() const { return m_table; }
    QWidget* errorPlotWidget() const;
    QWidget* gapPlotWidget() const;
    /// True when the error plot's legend is laid out beside the data, not over it.
    bool legendBesideData() const;
    /// Write <trial>_evaluation.csv and the figures (PNG and PDF) into a folder; the file names.
    QStringList exportTo(const QString& folder);
    /// The methods selected when the window opens: every registered method but auto (it re-runs
    /// all of them per gap: opt in), and none whose fill is identical to one already selected
    /// (the Lagrange polynomial at its default degree 5 is "Lagrange, degree 5").
    static std::vector<std::string> defaultMethodIds();
    /// The ids of the methods selected in the form.
    std::vector<std::string> selectedMethodIds() const;

signals:
    void finished(bool ok);

protected:
    void resizeEvent(QResizeEvent* event) override;

private:
    void onFinished(Result<EvalReport> r);
    void refreshPlots();
    void fitTableHeight();
    void onCellChanged();
    QString baseName() const;

    Document* m_document;
    EvalTableModel* m_model;
    QListWidget* m_markers;
    QListWidget* m_methods;
    QLineEdit* m_lengths;
    QSpinBox* m_gaps;
    QSpinBox* m_seed;
    QSpinBox* m_simultaneous; ///< EvalConfig::simultaneous: markers missing at once (1 = the target only)
    QPushButton* m_run;
    QPushButton* m_cancel;
    QProgressBar* m_progress;
    QLabel* m_status;
    QComboBox* m_length;
    QComboBox* m_statistic;
    QTableView* m_table;
    QCustomPlot* m_errorPlot;
    QCustomPlot* m_gapPlot;
    QSpinBox* m_gapIndex;
    QLabel* m_gapLabel;

    BackgroundJob<Result<EvalReport>> m_job { this };
    std::shared_ptr<const EvalReport> m_report;
};

} // namespace trajfill::ui
