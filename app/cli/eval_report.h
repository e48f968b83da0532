// SPDX-License-Identifier: GPL-3.0-or-later
// The evaluation report as evaluate and paper print and write it.
#pragma once

#include "cli.h"

#include <trajfill/eval/evaluation.h>

#include <iosfwd>
#include <string>

namespace trajfill::cli {

/// The protocol as run: trial, punched gaps, co-blanked markers, node rules.
std::string describeConfig(const Trial& t, const EvalReport& r);

/// The paper's Table 1 layout: one block per gap length, markers down, methods across; refusals marked '*' and listed,
/// then the report's warnings.
void printTable(const Trial& t, const EvalReport& r, std::ostream& out);

/// --csv: the statistics as evaluationCsv (core) writes them, atomically; exit 3 when it fails.
bool writeCsv(const EvalReport& r, const std::string& path, Context& ctx);

} // namespace trajfill::cli
