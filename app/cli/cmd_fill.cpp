// SPDX-License-Identifier: GPL-3.0-or-later
// fill, evaluate, paper: placeholder until the fill engine lands.
#include "cli.h"

#include <CLI/CLI.hpp>

namespace trajfill::cli {

void addFillCommands(CLI::App&, Context&) { }

} // namespace trajfill::cli
