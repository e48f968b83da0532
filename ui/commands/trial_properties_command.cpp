// SPDX-License-Identifier: GPL-3.0-or-later
#include "commands/trial_properties_command.h"

#include "commands/command_ids.h"
#include "document.h"

#include <QCoreApplication>

namespace trajfill::ui {

TrialPropertiesCommand::TrialPropertiesCommand(
    Document* document, const TrialProperties& before, const TrialProperties& after, QUndoCommand* parent)
    : QUndoCommand(QCoreApplication::translate("TrialPropertiesCommand", "Trial properties"), parent)
    , m_document(document)
    , m_before(before)
    , m_after(after)
{
    if (before == after)
        setObsolete(true);
}

void TrialPropertiesCommand::redo()
{
    m_document->setProperties(m_after);
}

void TrialPropertiesCommand::undo()
{
    m_document->setProperties(m_before);
}

int TrialPropertiesCommand::id() const
{
    return static_cast<int>(CommandId::TrialProperties);
}

} // namespace trajfill::ui
