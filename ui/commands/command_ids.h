// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

namespace trajfill::ui {

/// QUndoCommand::id() values. Fills never merge; ids only name the command kind.
enum class CommandId {
    ApplyFill = 1,
    BatchFill,
    TrialProperties,
    EditSamples,
    TrialEdit,
};

} // namespace trajfill::ui
