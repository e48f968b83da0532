// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/model/frame_range.h>

#include <QMainWindow>
#include <QStringList>

#include <functional>
#include <optional>
#include <vector>

class QAction;
class QCheckBox;
class QComboBox;
class QDialog;
class QLabel;
class QLineEdit;
class QMenu;
class QPlainTextEdit;
class QProgressDialog;
class QPushButton;
class QSortFilterProxyModel;
class QSpinBox;
class QStackedWidget;
class QTableView;
class QToolButton;

namespace trajfill::ui {

class CompareView;
class EvaluationWindow;
class Document;
class FillController;
class GapTableModel;
class LoadJob;
class MarkerListModel;
class ParamForm;
class TracePlotWidget;

/// The editor window: marker list, gap table, trace plots, fill panel. Holds no algorithm:
/// files go through core readers/writers, fills through FillController.
class MainWindow : public QMainWindow
{
    Q_OBJECT
public:
    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    /// Off: no modal dialogs (tests, screenshots); errors go to the status bar and lastMessage().
    void setInteractive(bool interactive) { m_interactive = interactive; }
    /// Answer for "save changes?" when not interactive (default Discard).
    void setUnsavedAnswer(std::function<int()> answer) { m_unsavedAnswer = std::move(answer); }

    /// Start loading a file off the GUI thread; emits loadFinished(). False if refused now
    /// (unsaved changes kept by the user, or a load already running).
    bool openFile(const QString& path);
    /// Write the document; after writing, read the file back and compare. C3D saves mark the
    /// document clean. Returns false when the write failed (the document is unchanged).
    bool saveTo(const QString& path, const QString& formatId = QStringLiteral("c3d"), bool exportOnly = false);
    /// Ask Save / Discard / Cancel if there are unsaved changes. True = go on.
    bool maybeSave();

    /// Select a gap (0-based frames) in the table and the plots: previews it at once.
    void selectGap(std::size_t marker, FrameRange range);
    bool selectFirstGap();
    void nextGap(int direction);
    bool applyPreview();
    /// Batch fill. scope: 0 = current marker, 1 = selected markers, 2 = the whole trial.
    void fillAll(int scope);
    void setMethod(const QString& id);
    void setMaxGap(int frames);
    void showCompare(bool on);
    /// Open the evaluation mode on the current trial (a non-modal window; nullptr without a trial).
    EvaluationWindow* openEvaluation();

    static QString findSampleTrial();

    Document* document() const { return m_document; }
    FillController* fillController() const { return m_fill; }
    TracePlotWidget* tracePlot() const { return m_plot; }
    MarkerListModel* markerModel() const { return m_markerModel; }
    GapTableModel* gapModel() const { return m_gapModel; }
    QSortFilterProxyModel* markerProxy() const { return m_markerProxy; }
    QTableView* markerView() const { return m_markerView; }
    QTableView* gapView() const { return m_gapView; }
    ParamForm* paramForm() const { return m_paramForm; }
    CompareView* compareView() const { return m_compare; }
    QString lastMessage() const { return m_lastMessage; }
    QString previewText() const;
    QString batchSummary() const;
    int currentMarker() const { return m_currentMarker; }
    QAction* action(const QString& name) const;
    /// Every warning the reader gave for the open file (empty for documents set directly).
    QStringList readerWarnings() const { return m_warnings; }
    /// List all reader warnings in a non-modal dialog (nullptr when there are none).
    QDialog* showReaderWarnings();

signals:
    void loadFinished(bool ok, const QString& message);
    void saveFinished(bool ok, bool verified, const QString& message);

protected:
    void closeEvent(QCloseEvent* event) override;
    void dragEnterEvent(QDragEnterEvent* event) override;
    void dropEvent(QDropEvent* event) override;

private:
    void buildActions();
    void buildDocks();
    void buildFillPanel(QWidget* panel);
    void readSettings();
    void writeSettings();
    void updateTitle();
    void updateRecentMenu();
    void addRecent(const QString& path);
    void report(const QString& message, bool error = false);
    /// A fill was applied (at once, or when auto's deferred answer arrived): say so, keep it selected.
    void onPreviewApplied(std::size_t marker, trajfill::FrameRange gap);
    void updateWarnings();
    void fitListDocks();

    void onLoadFinished();
    void onMarkerSelected();
    void onGapSelected();
    void onGapActivated(const QModelIndex& index);
    void onPreviewChanged();
    void onMethodChanged();
    void onTrialReset();
    void updateMaxGapLabel();
    void selectMarker(int marker);
    std::vector<std::size_t> selectedMarkers() const;

    void open();
    bool save();
    bool saveAs();
    void exportText();

    Document* m_document;
    FillController* m_fill;
    LoadJob* m_load;
    MarkerListModel* m_markerModel;
    GapTableModel* m_gapModel;
    QSortFilterProxyModel* m_markerProxy;
    QSortFilterProxyModel* m_gapProxy;

    QStackedWidget* m_stack = nullptr;
    TracePlotWidget* m_plot = nullptr;
    CompareView* m_compare = nullptr;
    QTableView* m_markerView = nullptr;
    QTableView* m_gapView = nullptr;
    QLineEdit* m_filter = nullptr;
    QCheckBox* m_allGaps = nullptr;
    QComboBox* m_method = nullptr;
    QLabel* m_methodHelp = nullptr;
    ParamForm* m_paramForm = nullptr;
    QLabel* m_previewLabel = nullptr;
    QPushButton* m_applyButton = nullptr;
    QSpinBox* m_maxGap = nullptr;
    QLabel* m_maxGapMs = nullptr;
    QPlainTextEdit* m_summary = nullptr;
    QLabel* m_cursorLabel = nullptr;
    QToolButton* m_warningsButton = nullptr;
    QLabel* m_sampleLabel = nullptr;
    QMenu* m_recentMenu = nullptr;
    QProgressDialog* m_progress = nullptr;

    QStringList m_recent;
    QStringList m_warnings;
    QString m_lastFolder;
    QString m_lastMessage;
    QString m_pendingPath;
    bool m_interactive = true;
    std::function<int()> m_unsavedAnswer;
    int m_currentMarker = -1;
    bool m_selecting = false;
};

} // namespace trajfill::ui
