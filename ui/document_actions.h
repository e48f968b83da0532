// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QKeySequence>
#include <QList>
#include <QObject>

class QAction;
class QMenu;
class QMainWindow;
class QWidget;

namespace trajfill::ui {

class Document;

/// An action of the window: its object name (actionOpen, ...), text and shortcuts; added to
/// `window`, so its shortcuts work wherever the focus is in it.
QAction* makeAction(QWidget* window, const char* name, const QString& text, const QList<QKeySequence>& keys = {});
class FillController;

/// Every command of the editor window as a QAction, with its text, shortcut and object name
/// (actionOpen, actionApply, ...), enabled from the document's state: the file and batch
/// actions need a trial, Apply a preview, Reader Warnings a warning. The window connects
/// them to what they do and puts them in its menus and tool bar.
class DocumentActions : public QObject
{
    Q_OBJECT
public:
    /// The actions are added to `window`, so their shortcuts work wherever the focus is in it.
    DocumentActions(Document* document, FillController* fill, QWidget* window);

    QAction* const open;
    QAction* const openSample;
    QAction* const save;
    QAction* const saveAs;
    QAction* const exportText;
    QAction* const quit;
    QAction* const undo;
    QAction* const redo;
    QAction* const apply;
    QAction* const nextGap;
    QAction* const previousGap;
    QAction* const fillMarker;
    QAction* const fillSelected;
    QAction* const fillTrial;
    QAction* const evaluate;
    QAction* const fit;
    QAction* const zoomGap;
    QAction* const allGaps;
    QAction* const compare;
    QAction* const readerWarnings;
    QAction* const trialProperties;

    QList<QAction*> all() const;
    /// The action of this object name, or nullptr.
    QAction* find(const QString& objectName) const;

    /// The window's menus (File, Edit (object name editMenu), Trial, Fill, View) and its main tool bar,
    /// in the editor's order.
    /// `recent` goes under File > Open; the View menu ends with `toggles` (the docks').
    void addMenusAndToolBar(QMainWindow* window, QMenu* recent, const QList<QAction*>& toggles) const;

    /// While another preview (a repair fix) is shown, Apply (Enter) is enabled for it.
    void setOtherPreviewShown(bool shown);
    /// Whether the open file gave reader warnings.
    void setHasReaderWarnings(bool has);

private:
    void updateFromDocument();
    void updateFromPreview();

    Document* m_document;
    FillController* m_fill;
    bool m_otherPreview = false;
};

} // namespace trajfill::ui
