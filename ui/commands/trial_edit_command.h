// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/model/trial.h>

#include <QUndoCommand>

namespace trajfill::ui {

class Document;

/// A structural edit (rename a marker, delete a marker, crop the trial) as one undo step: holds the
/// trial as it is after the edit and exchanges it with the document's on redo and undo, so undo
/// restores the trial bit for bit. The constructor changes nothing (QUndoStack::push() calls redo()).
class TrialEditCommand : public QUndoCommand
{
public:
    TrialEditCommand(Document* document, Trial after, const QString& text, QUndoCommand* parent = nullptr);

    void redo() override;
    void undo() override;
    int id() const override;

private:
    Document* m_document;
    Trial m_other; ///< the trial not in the document: after the edit before redo(), before it after
};

} // namespace trajfill::ui
