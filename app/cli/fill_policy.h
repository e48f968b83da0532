// SPDX-License-Identifier: GPL-3.0-or-later
// A fill policy: how a lab fills its trials, written once as a JSON file and used by `fill --policy` and `batch
// --policy` (docs/batch.md documents the fields).
#pragma once

#include <trajfill/fill/batch.h>
#include <trajfill/util/result.h>

#include <string>
#include <vector>

namespace trajfill::cli {

struct FillPolicy
{
    /// method, params, rules, maxGapFrames, holdEnds, fillSuspect (markers, threads, progress unset).
    BatchFillOptions options;
    std::vector<std::string> includeDonors, excludeDonors;
};

/// Parses a policy file's text. Every method and parameter is checked against the fill registry; an unknown
/// field is an error (a misspelt "max_gap" must not be ignored). Errors start with `name`.
Result<FillPolicy> parseFillPolicy(const std::string& text, const std::string& name);
/// Reads and parses a policy file.
Result<FillPolicy> readFillPolicy(const std::string& path);

} // namespace trajfill::cli
