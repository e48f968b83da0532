// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli.h"

#include <iostream>

int main(int argc, char** argv)
{
    std::vector<std::string> args(argv, argv + argc);
    return trajfill::cli::run(args, std::cout, std::cerr);
}
