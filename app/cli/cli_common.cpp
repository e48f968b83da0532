// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli_common.h"

#include <trajfill/fill/donors.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ostream>
#include <sstream>
#include <sys/stat.h>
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
    // A pipe, a terminal or a device has no size to map: say what it is rather than "empty (0 bytes)".
    struct stat st
    {
    };
    if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode)) {
        const char* what = S_ISFIFO(st.st_mode) ? "a pipe (FIFO)"
            : S_ISCHR(st.st_mode)               ? "a character device (a terminal or a device node)"
            : S_ISBLK(st.st_mode)               ? "a block device"
            : S_ISSOCK(st.st_mode)              ? "a socket"
                                                : "not a regular file";
        reportError(ctx,
            makeError(ErrorCode::Io,
                path + ": is " + std::string(what)
                    + "; TrajFill reads regular files only (save the data to a file first)"),
            kBadInput);
        return std::nullopt;
    }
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

CLI::Validator seedValidator()
{
    return CLI::Validator(
        [](std::string& s) -> std::string {
            if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
                return "the seed must be a whole number from 0 to 18446744073709551615, not '" + s + "'";
            return {};
        },
        "SEED");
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

bool checkOutputFormat(const std::string& path, const std::string& formatId, Context& ctx)
{
    const TrialFormat* f = formatId.empty() ? builtinFormats().writerForPath(path) : builtinFormats().find(formatId);
    if (!f)
        return usageError(ctx, path + ": cannot tell which format to write; use .c3d, .trc, .txt, .csv or .tsv");
    if (!f->canWrite())
        return usageError(ctx, path + ": " + f->displayName() + " cannot be written");
    return true;
}

bool writeTrial(
    const Trial& t, const std::string& path, const std::string& formatId, const WriteOptions& options, Context& ctx)
{
    if (!checkOutputFormat(path, formatId, ctx))
        return false;
    // The arguments were checked: whatever fails now (a trial the format cannot hold, a folder that cannot be
    // written, a symlink or FIFO without --force) is the operation failing, 3.
    std::vector<std::string> said;
    WriteOptions o = options;
    o.warnings = &said;
    if (auto st = writeTrialFile(t, path, formatId, o); !st)
        return reportError(ctx, st.error(), kFailed);
    for (const auto& w : said)
        *ctx.err << "warning: " << path << ": " << w << "\n";
    return true;
}

} // namespace trajfill::cli
