// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli_common.h"

#include <trajfill/fill/donors.h>

#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>
#include <utility>

namespace trajfill::cli {

std::string fmt(double v, int decimals)
{
    if (!std::isfinite(v))
        return "-";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

std::vector<std::string> splitList(const std::string& s, char sep)
{
    std::vector<std::string> out;
    std::string cur;
    std::istringstream in(s);
    while (std::getline(in, cur, sep))
        if (!cur.empty())
            out.push_back(cur);
    return out;
}

std::optional<ReadOutcome> loadTrial(const std::string& path, Context& ctx, bool quietWarnings)
{
    auto r = readTrialFile(path);
    if (!r) {
        reportError(ctx, r.error(), kBadInput);
        return std::nullopt;
    }
    if (!quietWarnings)
        for (const auto& w : r->warnings)
            *ctx.err << "warning: " << path << ": " << w << "\n";
    return std::move(r).value();
}

bool usageError(Context& ctx, const std::string& message)
{
    *ctx.err << "trajfill-cli: " << message << "\n";
    ctx.exitCode = kUsage;
    return false;
}

int exitCodeFor(const Error& error)
{
    return error.code == ErrorCode::InvalidArgument ? kUsage : kFailed;
}

bool reportError(Context& ctx, const Error& error, int exitCode)
{
    *ctx.err << "trajfill-cli: " << error.describe() << "\n";
    ctx.exitCode = exitCode;
    return false;
}

std::string knownMethods()
{
    std::string known;
    for (const auto& id : builtinFillMethods().ids())
        known += (known.empty() ? "" : ", ") + id;
    return known;
}

const FillMethod* findMethod(const std::string& id, Context& ctx)
{
    const FillMethod* m = builtinFillMethods().find(id);
    if (!m)
        usageError(ctx, "unknown method '" + id + "' (known: " + knownMethods() + ")");
    return m;
}

bool resolveMarkers(
    const Trial& t, const std::string& list, const std::string& file, std::vector<std::size_t>& out, Context& ctx)
{
    for (const auto& label : splitList(list)) {
        const int m = t.findMarkerByName(label);
        if (m < 0)
            return usageError(ctx, file + ": no marker named '" + label + "'");
        out.push_back(static_cast<std::size_t>(m));
    }
    return true;
}

bool applyDonorOverrides(
    Trial& t, const std::string& include, const std::string& exclude, const std::string& file, Context& ctx)
{
    for (const auto& [list, use] :
        { std::pair { include, DonorUse::Always }, std::pair { exclude, DonorUse::Never } }) {
        const auto unknown = setDonorUse(t, splitList(list), use);
        if (!unknown.empty())
            return usageError(ctx, file + ": no marker named '" + unknown.front() + "'");
    }
    return true;
}

bool parseParams(const FillMethod& method, const std::vector<std::string>& items, ParamValues& out, Context& ctx)
{
    for (const auto& item : items) {
        const auto eq = item.find('=');
        if (eq == std::string::npos || eq == 0)
            return usageError(ctx, "parameter '" + item + "' is not key=value");
        const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
        if (auto st = validateParam(method, key, value); !st)
            return usageError(ctx, st.error().message);
        out.set(key, value);
    }
    return true;
}

bool checkMarkerParams(
    const FillMethod& method, const ParamValues& values, const Trial& t, const std::string& file, Context& ctx)
{
    if (auto st = validateMarkerParams(method, values, t); !st)
        return usageError(ctx, file + ": " + st.error().message);
    return true;
}

WriteOptions cliWriteOptions(const std::string& path, const std::string& formatId)
{
    WriteOptions o;
    const TrialFormat* f = formatId.empty() ? builtinFormats().writerForPath(path) : builtinFormats().find(formatId);
    o.precision = f && f->id() == "mokka" ? 6 : kExactPrecision;
    return o;
}

bool writeTrial(
    const Trial& t, const std::string& path, const std::string& formatId, const WriteOptions& options, Context& ctx)
{
    if (auto st = writeTrialFile(t, path, formatId, options); !st)
        return reportError(ctx, st.error(), exitCodeFor(st.error()));
    return true;
}

} // namespace trajfill::cli
