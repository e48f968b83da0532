// SPDX-License-Identifier: GPL-3.0-or-later
// Factories of the built-in formats (private to core).
#pragma once

#include <trajfill/io/formats.h>

#include <memory>

namespace trajfill {

std::unique_ptr<TrialFormat> makeC3dFormat();
std::unique_ptr<TrialFormat> makeTrcFormat();
std::unique_ptr<TrialFormat> makeMokkaFormat();
std::unique_ptr<TrialFormat> makeNexusCsvFormat();
std::unique_ptr<TrialFormat> makeCsvFormat();
std::unique_ptr<TrialFormat> makeQtmTsvFormat();
std::unique_ptr<TrialFormat> makeMotiveCsvFormat();

} // namespace trajfill
