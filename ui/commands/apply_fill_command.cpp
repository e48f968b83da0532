// SPDX-License-Identifier: GPL-3.0-or-later
#include "commands/apply_fill_command.h"

#include "commands/command_ids.h"
#include "document.h"

namespace trajfill::ui {

ApplyFillCommand::ApplyFillCommand(Document* document, TrajectoryPatch patch, const QString& text, QUndoCommand* parent)
    : QUndoCommand(text, parent)
    , m_document(document)
    , m_patch(std::move(patch))
{
    if (m_patch.range.empty())
        setObsolete(true);
}

void ApplyFillCommand::redo()
{
    m_document->swapPatch(m_patch);
}

void ApplyFillCommand::undo()
{
    m_document->swapPatch(m_patch);
}

int ApplyFillCommand::id() const
{
    return static_cast<int>(CommandId::ApplyFill);
}

} // namespace trajfill::ui
