// SPDX-License-Identifier: GPL-3.0-or-later
// trajfill-cli run in-process, as the CLI tests call it: its exit status and what it printed.
#pragma once

#include "cli.h"

#include <sstream>
#include <string>
#include <vector>

namespace trajfill::test {

struct CliRun
{
    int status = -1;
    std::string out, err;
};

/// cli::run with "trajfill-cli" as argv[0].
inline CliRun runCli(std::vector<std::string> args)
{
    args.insert(args.begin(), "trajfill-cli");
    std::ostringstream out, err;
    CliRun r;
    r.status = cli::run(args, out, err);
    r.out = out.str();
    r.err = err.str();
    return r;
}

} // namespace trajfill::test
