// SPDX-License-Identifier: GPL-3.0-or-later
// What the trajfill-cli commands share: loading a trial, error reporting and exit codes,
// number formatting, list splitting, write options.
#pragma once

#include "cli.h"

#include <trajfill/io/formats.h>

#include <string>

namespace trajfill::cli {

/// How the CLI writes a trial to `path` (format `formatId`, empty = from the extension): TRC and
/// CSV with exact coordinates, Mokka text with 6 significant digits as Mokka writes. Stated here
/// rather than taken from WriteOptions' default, so the files the CLI writes do not change with it.
WriteOptions cliWriteOptions(const std::string& path, const std::string& formatId = {});

} // namespace trajfill::cli
