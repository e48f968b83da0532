// SPDX-License-Identifier: GPL-3.0-or-later
// What the trajfill-cli commands share: loading a trial, error reporting and exit codes, number formatting, lists,
// marker and parameter arguments, write options.
#pragma once

#include "cli.h"

#include <trajfill/fill/fill_method.h>
#include <trajfill/io/formats.h>
#include <trajfill/util/result.h>

#include <CLI/CLI.hpp>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace trajfill::cli {

/// printf "%.<decimals>f" in the C locale; "-" for a value that is not finite.
std::string fmt(double v, int decimals);

/// "a,b,,c" -> {a, b, c} (empty items dropped).
std::vector<std::string> splitList(const std::string& s, char sep = ',');

/// --seed: a whole number from 0 to 2^64-1 (CLI11 alone would take "-1" as 2^64-1).
CLI::Validator seedValidator();

/// Reads a file for a command. On failure prints the error and sets exit status 2; otherwise prints the reader's
/// warnings ("warning: FILE: ...") unless quietWarnings (JSON output).
std::optional<ReadOutcome> loadTrial(const std::string& path, Context& ctx, bool quietWarnings = false);

/// Prints "trajfill-cli: MESSAGE" and sets exit status 1. Returns false, for `return usageError(...)`.
bool usageError(Context& ctx, const std::string& message);

/// The exit status for an operation's error: 1 when it is a bad argument of the user's, else 3.
int exitCodeFor(const Error& error);
/// Prints "trajfill-cli: " + the error and sets ctx.exitCode to `exitCode`. Returns false.
bool reportError(Context& ctx, const Error& error, int exitCode);

/// "linear, lagrange2, ..." (every registered fill method id).
std::string knownMethods();
/// The fill method with this id; prints "unknown method ..." (exit 1) and returns null otherwise.
const FillMethod* findMethod(const std::string& id, Context& ctx);

/// Resolves comma-separated labels to marker indexes; false (exit 1) on an unknown label.
bool resolveMarkers(
    const Trial& t, const std::string& list, const std::string& file, std::vector<std::size_t>& out, Context& ctx);

/// --include-donors / --exclude-donors: the user's override of the donor rule (roles).
bool applyDonorOverrides(
    Trial& t, const std::string& include, const std::string& exclude, const std::string& file, Context& ctx);

/// key=value items checked by validateParam (core) and stored in `out`; false (exit 1) on the first bad one.
bool parseParams(const FillMethod& method, const std::vector<std::string>& items, ParamValues& out, Context& ctx);

/// Marker-valued parameters name markers of the trial (validateMarkerParams); false (exit 1) otherwise.
bool checkMarkerParams(
    const FillMethod& method, const ParamValues& values, const Trial& t, const std::string& file, Context& ctx);

/// How the CLI writes a trial to `path` (format `formatId`, empty = from the extension): TRC and CSV with exact
/// coordinates, Mokka text with 6 significant digits as Mokka writes. Stated here rather than taken from WriteOptions'
/// default, so the files the CLI writes do not change with it.
WriteOptions cliWriteOptions(const std::string& path, const std::string& formatId = {});

/// The output path's extension (or formatId) names a format TrajFill writes; false (exit 1) otherwise. Commands
/// check it before reading and filling, so a typo in OUT does not cost a long fill.
bool checkOutputFormat(const std::string& path, const std::string& formatId, Context& ctx);

/// writeTrialFile; on failure prints the error with exit status 1 (no format for the path) or 3 (the trial
/// cannot be saved in that format, or the file cannot be written: over a symlink, FIFO or device node only
/// with options.force).
bool writeTrial(
    const Trial& t, const std::string& path, const std::string& formatId, const WriteOptions& options, Context& ctx);

} // namespace trajfill::cli
