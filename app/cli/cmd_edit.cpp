// SPDX-License-Identifier: GPL-3.0-or-later
// trajfill-cli edit: the repair edits of trajfill/edit, applied in the order given on the command line, and the
// result written like convert writes (docs/edit.md).
#include "cli.h"
#include "cli_common.h"

#include <trajfill/edit/edits.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <map>
#include <memory>
#include <optional>
#include <ostream>

namespace trajfill::cli {

namespace {

enum class OpKind { Delete, Swap, Assign, Rename, DeleteMarker, Crop, Smooth };

struct OpSpec
{
    OpKind kind;
    const char* name;
    const char* help;
};

constexpr OpSpec kOps[] = {
    { OpKind::Delete, "--delete", "M[,M2...]:F1-F2  make frames F1-F2 of the markers missing (a spike becomes a gap)" },
    { OpKind::Swap, "--swap", "A,B:F1-F2  exchange the samples of markers A and B over frames F1-F2" },
    { OpKind::Assign, "--assign",
        "FROM,TO:F1-F2  move the samples of FROM (e.g. an unlabelled *12) over F1-F2 to TO, which must be missing "
        "there" },
    { OpKind::Rename, "--rename", "A=B  rename marker A to B" },
    { OpKind::DeleteMarker, "--delete-marker", "M[,M2...]  remove points from the trial" },
    { OpKind::Crop, "--crop", "F1-F2  keep frames F1-F2 only (they keep their numbers)" },
    { OpKind::Smooth, "--smooth",
        "M[,M2...]:cutoff=HZ[,order=N][:F1-F2]  zero-lag Butterworth low-pass (order 2, 4, 6 or 8, default 4; -3 dB "
        "at the cutoff), over frames F1-F2 or the whole trial" },
};

/// One edit as given: its option name and value, parsed.
struct Op
{
    OpKind kind = OpKind::Delete;
    std::string text; ///< "--delete LANK:100-120", for messages
    std::vector<std::string> markers; ///< labels (or bare names) as given
    std::string newLabel; ///< rename
    std::optional<std::pair<std::int64_t, std::int64_t>> frames; ///< file frames, inclusive
    edit::ButterworthOptions smooth;
};

bool parseInt(const std::string& s, std::int64_t& out)
{
    const char* end = s.data() + s.size();
    const auto [p, ec] = std::from_chars(s.data(), end, out);
    return !s.empty() && ec == std::errc() && p == end;
}

/// "F1-F2" or "F" (file frame numbers, inclusive; F1 may be negative, as in a TRC numbered from -5).
std::optional<std::pair<std::int64_t, std::int64_t>> parseFrames(const std::string& s)
{
    std::int64_t a = 0, b = 0;
    if (parseInt(s, a))
        return std::pair { a, a };
    const auto dash = s.find('-', 1);
    if (dash == std::string::npos || !parseInt(s.substr(0, dash), a) || !parseInt(s.substr(dash + 1), b) || b < a)
        return std::nullopt;
    return std::pair { a, b };
}

/// "HEAD:F1-F2": the head and the frames, split at the last ':' (labels such as "subject:LANK" contain ':').
bool splitFrames(const std::string& s, std::string& head, std::optional<std::pair<std::int64_t, std::int64_t>>& frames)
{
    const auto colon = s.rfind(':');
    if (colon == std::string::npos)
        return false;
    frames = parseFrames(s.substr(colon + 1));
    head = s.substr(0, colon);
    return frames.has_value() && !head.empty();
}

std::optional<Op> parseOp(OpKind kind, const std::string& name, const std::string& value, Context& ctx)
{
    Op op;
    op.kind = kind;
    op.text = name + " " + value;
    const auto bad = [&](const std::string& why) -> std::optional<Op> {
        usageError(ctx, op.text + ": " + why);
        return std::nullopt;
    };
    const std::string framesHelp = "the frames must be F1-F2 (the file's frame numbers, inclusive)";
    std::string head;
    switch (kind) {
    case OpKind::Delete:
    case OpKind::Swap:
    case OpKind::Assign: {
        if (!splitFrames(value, head, op.frames))
            return bad("expected " + std::string(kind == OpKind::Delete ? "M:F1-F2" : "A,B:F1-F2") + "; " + framesHelp);
        op.markers = splitList(head);
        if (kind != OpKind::Delete && op.markers.size() != 2)
            return bad("expected two markers, A,B");
        if (op.markers.empty())
            return bad("no marker given");
        break;
    }
    case OpKind::Rename: {
        const auto eq = value.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == value.size())
            return bad("expected OLD=NEW");
        op.markers = { value.substr(0, eq) };
        op.newLabel = value.substr(eq + 1);
        break;
    }
    case OpKind::DeleteMarker:
        op.markers = splitList(value);
        if (op.markers.empty())
            return bad("no marker given");
        break;
    case OpKind::Crop:
        op.frames = parseFrames(value);
        if (!op.frames)
            return bad(framesHelp);
        break;
    case OpKind::Smooth: {
        // M[,M2]:cutoff=6[,order=4][:F1-F2]
        std::string rest = value;
        if (const auto colon = rest.rfind(':'); colon != std::string::npos && parseFrames(rest.substr(colon + 1))) {
            op.frames = parseFrames(rest.substr(colon + 1));
            rest = rest.substr(0, colon);
        }
        const auto colon = rest.rfind(':');
        if (colon == std::string::npos || rest.find('=', colon) == std::string::npos)
            return bad("expected M:cutoff=HZ[,order=N][:F1-F2]");
        op.markers = splitList(rest.substr(0, colon));
        if (op.markers.empty())
            return bad("no marker given");
        bool haveCutoff = false;
        for (const auto& kv : splitList(rest.substr(colon + 1))) {
            const auto eq = kv.find('=');
            const std::string key = kv.substr(0, eq), v = eq == std::string::npos ? "" : kv.substr(eq + 1);
            if (key == "cutoff") {
                std::size_t used = 0;
                try {
                    op.smooth.cutoffHz = std::stod(v, &used);
                } catch (const std::exception&) {
                    used = 0;
                }
                if (used == 0 || used != v.size())
                    return bad("cutoff must be a number of Hz, not '" + v + "'");
                haveCutoff = true;
            } else if (key == "order") {
                std::int64_t n = 0;
                if (!parseInt(v, n) || (n != 2 && n != 4 && n != 6 && n != 8))
                    return bad("order must be 2, 4, 6 or 8 (of the zero-lag result), not '" + v + "'");
                op.smooth.order = static_cast<int>(n);
            } else {
                return bad("unknown smoothing parameter '" + key + "' (known: cutoff, order)");
            }
        }
        if (!haveCutoff)
            return bad("give the cutoff, e.g. cutoff=6 (Hz)");
        break;
    }
    }
    return op;
}

/// The marker a user named, or a usage error naming the op.
std::optional<std::size_t> findMarker(const Trial& t, const Op& op, const std::string& name, Context& ctx)
{
    const int m = t.findMarkerByName(name);
    if (m < 0) {
        usageError(ctx, op.text + ": no marker named '" + name + "' (at this point of the edits)");
        return std::nullopt;
    }
    return static_cast<std::size_t>(m);
}

FrameRange rangeOf(const Trial& t, const Op& op)
{
    if (!op.frames)
        return { 0, static_cast<std::int64_t>(t.frameCount()) };
    return { t.toIndex(op.frames->first), t.toIndex(op.frames->second) + 1 };
}

bool failed(Context& ctx, const Op& op, const Error& e)
{
    *ctx.err << "trajfill-cli: " << op.text << ": " << e.describe() << "\n";
    ctx.exitCode = kFailed;
    return false;
}

/// Apply one edit; false (exit 1 or 3, said) when it cannot be.
bool apply(Trial& t, const Op& op, Context& ctx)
{
    const auto applyPatches = [&](Result<std::vector<TrajectoryPatch>> r) {
        if (!r)
            return failed(ctx, op, r.error());
        for (TrajectoryPatch& p : *r)
            p.swapWith(t);
        return true;
    };
    std::vector<std::size_t> idx;
    if (op.kind != OpKind::DeleteMarker && op.kind != OpKind::Crop)
        for (const auto& name : op.markers) {
            const auto m = findMarker(t, op, name, ctx);
            if (!m)
                return false;
            idx.push_back(*m);
        }
    switch (op.kind) {
    case OpKind::Delete:
        for (std::size_t m : idx)
            if (!applyPatches(edit::deleteRange(t, m, rangeOf(t, op))))
                return false;
        return true;
    case OpKind::Swap: return applyPatches(edit::swapRange(t, idx[0], idx[1], rangeOf(t, op)));
    case OpKind::Assign: return applyPatches(edit::assignRange(t, idx[0], idx[1], rangeOf(t, op)));
    case OpKind::Smooth:
        for (std::size_t m : idx)
            if (!applyPatches(edit::smoothRange(t, m, rangeOf(t, op), op.smooth)))
                return false;
        return true;
    case OpKind::Rename:
        if (auto st = edit::renameMarker(t, idx[0], op.newLabel); !st)
            return failed(ctx, op, st.error());
        return true;
    case OpKind::DeleteMarker:
        for (const auto& name : op.markers) {
            const auto m = findMarker(t, op, name, ctx);
            if (!m)
                return false;
            if (auto r = edit::deleteMarker(t, *m); !r)
                return failed(ctx, op, r.error());
        }
        return true;
    case OpKind::Crop:
        if (auto st = edit::cropTrial(t, rangeOf(t, op)); !st)
            return failed(ctx, op, st.error());
        return true;
    }
    return false;
}

} // namespace

void addEditCommand(CLI::App& app, Context& ctx)
{
    auto* cmd = app.add_subcommand("edit",
        "Repair a trial: delete frames of a marker, swap or assign samples between markers, rename or delete "
        "points, crop, smooth; the edits apply in the order given and are recorded in the C3D's TRAJFILL group");
    struct Opts
    {
        std::string in, out, to;
        bool force = false;
    };
    auto o = std::make_shared<Opts>();
    cmd->add_option("IN", o->in, "input trial")->required();
    cmd->add_option("OUT", o->out, "output file (format from --to or the extension: .c3d, .trc, .txt, .csv)")
        ->required();
    auto options = std::make_shared<std::vector<std::pair<CLI::Option*, OpKind>>>();
    for (const OpSpec& spec : kOps) {
        CLI::Option* opt = cmd->add_option(spec.name, spec.help)->type_size(1)->allow_extra_args(false);
        opt->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
        options->emplace_back(opt, spec.kind);
    }
    cmd->add_option("--to", o->to, "output format")->check(CLI::IsMember({ "c3d", "trc", "mokka", "csv" }));
    cmd->add_flag("--force", o->force,
        "write even when OUT is a symbolic link (to the file it names), a FIFO or a device node; refused otherwise");
    cmd->footer("Frames are the file's frame numbers, inclusive. Markers by label (or the part after a subject "
                "prefix). Exit status: 0 written, 1 bad usage, 2 unreadable input, 3 an edit failed (nothing "
                "written).");
    cmd->callback([cmd, o, options, &ctx] {
        // The edits in command-line order: CLI11 keeps every option occurrence in parse_order().
        std::vector<Op> ops;
        std::map<const CLI::Option*, std::size_t> next;
        for (const CLI::Option* opt : cmd->parse_order()) {
            for (const auto& [known, kind] : *options) {
                if (known != opt)
                    continue;
                const auto& results = opt->results();
                const std::size_t i = next[opt]++;
                if (i >= results.size())
                    break;
                auto op = parseOp(kind, opt->get_name(), results[i], ctx);
                if (!op)
                    return;
                ops.push_back(std::move(*op));
            }
        }
        if (ops.empty()) {
            usageError(
                ctx, "edit: no edit given (--delete, --swap, --assign, --rename, --delete-marker, --crop, --smooth)");
            return;
        }
        if (!checkOutputFormat(o->out, o->to, ctx))
            return;
        auto ro = loadTrial(o->in, ctx);
        if (!ro)
            return;
        Trial& t = ro->trial;
        for (const Op& op : ops) {
            if (!apply(t, op, ctx))
                return;
            *ctx.out << "applied " << op.text << "\n";
        }
        // Written as convert writes (cliWriteOptions); text files with the default separator and empty cells.
        WriteOptions wo = cliWriteOptions(o->out, o->to);
        wo.force = o->force;
        if (!writeTrial(t, o->out, o->to, wo, ctx))
            return;
        *ctx.out << "wrote " << o->out << " (" << t.markers.size() << " markers, " << t.frameCount() << " frames, "
                 << ops.size() << (ops.size() == 1 ? " edit" : " edits") << ")\n";
    });
}

} // namespace trajfill::cli
