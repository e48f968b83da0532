// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli.h"

#include <trajfill/io/formats.h>
#include <trajfill/util/allocator.h>

#include <iostream>

int main(int argc, char** argv)
{
    trajfill::tuneAllocatorForFills();
    // Ctrl-C or a kill during a long write removes the half-written temporary file before the process ends.
    trajfill::installTempFileCleanupOnSignals();
    std::vector<std::string> args(argv, argv + argc);
    return trajfill::cli::run(args, std::cout, std::cerr);
}
