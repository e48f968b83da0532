// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli_common.h"

namespace trajfill::cli {

WriteOptions cliWriteOptions(const std::string& path, const std::string& formatId)
{
    WriteOptions o;
    const TrialFormat* f = formatId.empty() ? builtinFormats().writerForPath(path) : builtinFormats().find(formatId);
    o.precision = f && f->id() == "mokka" ? 6 : kExactPrecision;
    return o;
}

} // namespace trajfill::cli
