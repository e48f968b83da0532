// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/model/patch.h>

#include <QUndoCommand>

namespace trajfill::ui {

class Document;

/// One fill as one undo step. Holds the patch; redo() and undo() both swap it with the
/// document's trial, so undo restores the samples bit for bit. The constructor changes
/// nothing (QUndoStack::push() calls redo()).
class ApplyFillCommand : public QUndoCommand
{
public:
    ApplyFillCommand(Document* document, TrajectoryPatch patch, const QString& text, QUndoCommand* parent = nullptr);

    void redo() override;
    void undo() override;
    int id() const override;

    const TrajectoryPatch& patch() const { return m_patch; }

private:
    Document* m_document;
    TrajectoryPatch m_patch;
};

} // namespace trajfill::ui
