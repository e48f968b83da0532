// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <trajfill/model/trial_properties.h>

#include <QUndoCommand>

namespace trajfill::ui {

class Document;

/// Trial > Properties: the frame rate, units and first frame the user set, as one undo step.
class TrialPropertiesCommand : public QUndoCommand
{
public:
    TrialPropertiesCommand(Document* document, const TrialProperties& before, const TrialProperties& after,
        QUndoCommand* parent = nullptr);

    void redo() override;
    void undo() override;
    int id() const override;

private:
    Document* m_document;
    TrialProperties m_before, m_after;
};

} // namespace trajfill::ui
