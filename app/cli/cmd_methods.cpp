// SPDX-License-Identifier: GPL-3.0-or-later
// trajfill-cli methods
#include "cli.h"
#include "cli_common.h"

#include <trajfill/fill/fill_method.h>

#include <CLI/CLI.hpp>
#include <ostream>

namespace trajfill::cli {

void addMethodsCommand(CLI::App& app, Context& ctx)
{
    auto* cmd = app.add_subcommand("methods", "List the fill methods with their parameters");
    cmd->callback([&ctx] {
        std::ostream& out = *ctx.out;
        for (const auto& m : builtinFillMethods().methods()) {
            out << m->id() << "  " << m->displayName() << "\n    " << m->description() << "\n";
            for (const auto& p : m->parameters()) {
                out << "    --param " << p.key << "=";
                switch (p.kind) {
                case ParamSpec::Kind::Int: out << "N (" << fmt(p.min, 0) << ".." << fmt(p.max, 0) << ")"; break;
                case ParamSpec::Kind::Double: out << "X (" << p.min << ".." << p.max << ")"; break;
                case ParamSpec::Kind::Bool: out << "true|false"; break;
                case ParamSpec::Kind::Choice: {
                    std::string c;
                    for (const auto& ch : p.choices)
                        c += (c.empty() ? "" : "|") + ch;
                    out << c;
                    break;
                }
                case ParamSpec::Kind::Marker: out << "LABEL|auto"; break;
                case ParamSpec::Kind::MarkerList: out << "LABEL,LABEL,..."; break;
                }
                out << "  default " << (p.defaultValue.empty() ? "(automatic)" : p.defaultValue) << ": " << p.help
                    << "\n";
            }
        }
    });
}

} // namespace trajfill::cli
