// SPDX-License-Identifier: GPL-3.0-or-later
#include "document_actions.h"

#include "document.h"
#include "fill/fill_controller.h"

#include <QAction>
#include <QKeySequence>
#include <QMainWindow>
#include <QMenu>
#include <QMenuBar>
#include <QToolBar>
#include <QUndoStack>
#include <QWidget>

namespace trajfill::ui {

QAction* makeAction(QWidget* window, const char* name, const QString& text, const QList<QKeySequence>& keys)
{
    auto* a = new QAction(text, window);
    a->setObjectName(QLatin1String(name));
    a->setShortcuts(keys);
    window->addAction(a);
    return a;
}

namespace {

QAction* checkable(QAction* a)
{
    a->setCheckable(true);
    return a;
}

QAction* undoAction(Document* document, QWidget* window)
{
    QAction* a = document->undoStack()->createUndoAction(window, QObject::tr("&Undo"));
    a->setShortcuts({ QKeySequence::Undo });
    a->setObjectName(QStringLiteral("actionUndo"));
    window->addAction(a);
    return a;
}

QAction* redoAction(Document* document, QWidget* window)
{
    QAction* a = document->undoStack()->createRedoAction(window, QObject::tr("&Redo"));
    a->setShortcuts({ QKeySequence(QStringLiteral("Ctrl+Shift+Z")), QKeySequence(QStringLiteral("Ctrl+Y")) });
    a->setObjectName(QStringLiteral("actionRedo"));
    window->addAction(a);
    return a;
}

/// The tool bar's stand-in for the undo stack's Undo or Redo action: a short, fixed text
/// ("Undo"), so the buttons after it do not move as the step's name grows ("Undo Fill 270 gaps
/// (auto)"); that full text is the tool tip, and the Edit menu keeps the full action.
QAction* shortToolBarAction(QAction* full, const QString& text, QObject* parent)
{
    auto* a = new QAction(text, parent);
    a->setObjectName(full->objectName() + QStringLiteral("ToolBar"));
    auto sync = [a, full] {
        a->setEnabled(full->isEnabled());
        a->setToolTip(full->text().remove(QLatin1Char('&')));
    };
    QObject::connect(full, &QAction::changed, a, sync);
    QObject::connect(a, &QAction::triggered, full, &QAction::trigger);
    sync();
    return a;
}

} // namespace

DocumentActions::DocumentActions(Document* document, FillController* fill, QWidget* w)
    : QObject(w)
    , open(makeAction(w, "actionOpen", tr("&Open..."), { QKeySequence::Open }))
    , openSample(makeAction(w, "actionOpenSample", tr("Open &Sample Trial")))
    , save(makeAction(w, "actionSave", tr("&Save"), { QKeySequence::Save }))
    , saveAs(makeAction(w, "actionSaveAs", tr("Save &As..."), { QKeySequence(QStringLiteral("Ctrl+Shift+S")) }))
    , exportText(
          makeAction(w, "actionExport", tr("&Export Filled Text File..."), { QKeySequence(QStringLiteral("Ctrl+E")) }))
    , quit(makeAction(w, "actionQuit", tr("&Quit"), { QKeySequence::Quit }))
    , undo(undoAction(document, w))
    , redo(redoAction(document, w))
    , apply(makeAction(w, "actionApply", tr("&Apply Preview"),
          { QKeySequence(Qt::Key_Space), QKeySequence(Qt::Key_Return), QKeySequence(Qt::Key_Enter) }))
    , nextGap(makeAction(w, "actionNextGap", tr("&Next Gap"), { QKeySequence(Qt::Key_N) }))
    , previousGap(makeAction(w, "actionPrevGap", tr("&Previous Gap"), { QKeySequence(Qt::Key_P) }))
    , fillMarker(makeAction(
          w, "actionFillMarker", tr("Fill All Gaps of This &Marker"), { QKeySequence(QStringLiteral("Ctrl+M")) }))
    , fillSelected(makeAction(w, "actionFillSelected", tr("Fill Gaps of &Selected Markers")))
    , fillTrial(makeAction(
          w, "actionFillTrial", tr("Fill All Gaps of the &Trial"), { QKeySequence(QStringLiteral("Ctrl+Shift+F")) }))
    , evaluate(
          makeAction(w, "actionEvaluate", tr("&Evaluate Methods..."), { QKeySequence(QStringLiteral("Ctrl+Shift+E")) }))
    , fit(makeAction(w, "actionFit", tr("&Fit View"), { QKeySequence(Qt::Key_F) }))
    , zoomGap(makeAction(w, "actionZoomGap", tr("&Zoom to Selected Gap"), { QKeySequence(Qt::Key_Z) }))
    , allGaps(checkable(makeAction(w, "actionAllGaps", tr("Gaps of &All Markers"), { QKeySequence(Qt::Key_A) })))
    , compare(checkable(makeAction(w, "actionCompare", tr("&Compare Methods"), { QKeySequence(Qt::Key_C) })))
    , readerWarnings(makeAction(w, "actionReaderWarnings", tr("Reader &Warnings...")))
    , trialProperties(
          makeAction(w, "actionTrialProperties", tr("&Properties..."), { QKeySequence(QStringLiteral("Alt+Return")) }))
    , m_document(document)
    , m_fill(fill)
{
    setObjectName(QStringLiteral("documentActions"));
    readerWarnings->setEnabled(false);
    connect(document, &Document::markersReset, this, &DocumentActions::updateFromDocument);
    connect(fill, &FillController::previewChanged, this, &DocumentActions::updateFromPreview);
    updateFromDocument();
    updateFromPreview();
}

QList<QAction*> DocumentActions::all() const
{
    return { open, openSample, save, saveAs, exportText, quit, undo, redo, apply, nextGap, previousGap, fillMarker,
        fillSelected, fillTrial, evaluate, fit, zoomGap, allGaps, compare, readerWarnings, trialProperties };
}

QAction* DocumentActions::find(const QString& objectName) const
{
    for (QAction* a : all())
        if (a->objectName() == objectName)
            return a;
    return nullptr;
}

void DocumentActions::addMenusAndToolBar(QMainWindow* window, QMenu* recent, const QList<QAction*>& toggles) const
{
    QMenu* file = window->menuBar()->addMenu(tr("&File"));
    file->addAction(open);
    file->addMenu(recent);
    file->addAction(openSample);
    file->addSeparator();
    file->addActions({ save, saveAs, exportText });
    file->addSeparator();
    file->addAction(quit);

    QMenu* edit = window->menuBar()->addMenu(tr("&Edit"));
    edit->setObjectName(QStringLiteral("editMenu"));
    edit->addActions({ undo, redo });

    QMenu* trial = window->menuBar()->addMenu(tr("&Trial"));
    trial->addActions({ trialProperties, readerWarnings });

    QMenu* fill = window->menuBar()->addMenu(tr("F&ill"));
    fill->addActions({ apply, nextGap, previousGap });
    fill->addSeparator();
    fill->addActions({ fillMarker, fillSelected, fillTrial });
    fill->addSeparator();
    fill->addAction(evaluate);

    QMenu* view = window->menuBar()->addMenu(tr("&View"));
    view->addActions({ fit, zoomGap, allGaps, compare });
    view->addSeparator();
    view->addActions(toggles);

    QToolBar* bar = window->addToolBar(tr("Main"));
    bar->setObjectName(QStringLiteral("mainToolBar"));
    bar->addActions({ open, save });
    bar->addSeparator();
    bar->addActions({ shortToolBarAction(undo, tr("Undo"), bar), shortToolBarAction(redo, tr("Redo"), bar) });
    bar->addSeparator();
    bar->addActions({ previousGap, nextGap, apply, fit, compare });
}

void DocumentActions::setHasReaderWarnings(bool has)
{
    readerWarnings->setEnabled(has);
}

void DocumentActions::updateFromDocument()
{
    const bool has = m_document->hasTrial();
    for (QAction* a : { save, saveAs, exportText, fillMarker, fillSelected, fillTrial, trialProperties })
        a->setEnabled(has);
}

void DocumentActions::setOtherPreviewShown(bool shown)
{
    m_otherPreview = shown;
    updateFromPreview();
}

void DocumentActions::updateFromPreview()
{
    apply->setEnabled(m_fill->preview() != nullptr || m_otherPreview);
}

} // namespace trajfill::ui
