// SPDX-License-Identifier: GPL-3.0-or-later
// The evaluation statistics as CSV: the one writer of this table, for the CLI's --csv and the
// editor's evaluation export (columns documented in README.md and docs/fill-methods.md).
#pragma once

#include <trajfill/eval/evaluation.h>

#include <string>

namespace trajfill {

/// The header line's columns, in order; `simultaneous` stays last so readers that index from the
/// end keep working when columns are added before it.
inline constexpr const char* kEvaluationCsvHeader =
    "marker,method,gap_frames,gap_ms,gaps,failures,mean_mm,rmse_mm,median_mm,p95_mm,max_mm,simultaneous";

/// One CSV line per EvalStats row, after the header line, each ended by '\n'. Numbers: integers as
/// such, others with 6 significant digits in C-locale form whatever the process locale, a
/// non-finite value (no gap filled) as an empty field. Text fields (marker, method) are quoted
/// when they hold a comma, a double quote or a line end, with quotes doubled (RFC 4180).
std::string evaluationCsv(const EvalReport& report);

/// A CSV field as evaluationCsv writes text: quoted only when it must be.
std::string csvField(const std::string& text);

} // namespace trajfill
