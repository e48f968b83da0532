// SPDX-License-Identifier: GPL-3.0-or-later
#include "commands/trial_edit_command.h"

#include "commands/command_ids.h"
#include "document.h"

namespace trajfill::ui {

TrialEditCommand::TrialEditCommand(Document* document, Trial after, const QString& text, QUndoCommand* parent)
    : QUndoCommand(text, parent)
    , m_document(document)
    , m_other(std::move(after))
{
}

void TrialEditCommand::redo()
{
    m_document->swapTrial(m_other);
}

void TrialEditCommand::undo()
{
    m_document->swapTrial(m_other);
}

int TrialEditCommand::id() const
{
    return static_cast<int>(CommandId::TrialEdit);
}

} // namespace trajfill::ui
