// SPDX-License-Identifier: GPL-3.0-or-later
// Automatic method choice, measured on the trial itself: for a gap of L frames, up to
// `test-gaps` test gaps of the same length are punched into complete stretches of the same
// marker nearest the gap (each with floor(L/2)+5 valid frames either side, not overlapping one
// another), every other built-in method fills them, and the method with the lowest mean 3D error
// fills the real gap. A method that refuses a test gap or the real gap is out.
#include "fill/fill_util.h"
#include "fill/methods.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace trajfill {
namespace {

using namespace fillutil;

class AutoFill final : public FillMethod
{
public:
    std::string id() const override { return "auto"; }
    std::string displayName() const override { return "Automatic (best measured)"; }
    std::string description() const override
    {
        return "Punches test gaps of the same length into complete stretches of the marker near the gap, "
               "fills them with every method, and uses the method with the lowest measured error.";
    }
    std::vector<ParamSpec> parameters() const override
    {
        return { { "test-gaps", "Test gaps", ParamSpec::Kind::Int, "5", 1, 50, {},
                   "How many test gaps each method fills." },
                 { "search", "Search distance (frames)", ParamSpec::Kind::Int, "300", 10, 100000, {},
                   "How far from the gap test gaps may lie." } };
    }
    FillRequirements requirements(const ParamValues&, std::int64_t gapLength) const override
    {
        const int c = static_cast<int>(std::min<std::int64_t>(gapLength / 2 + 5, 500));
        return { c, c, 0 };
    }

    Result<FillOutcome> fill(const FillRequest& req) const override
    {
        if (auto st = checkRequest(req); !st)
            return st.error();
        const std::int64_t testGaps = req.params.integer("test-gaps", 5);
        const std::int64_t search = req.params.integer("search", 300);
        if (testGaps < 1 || testGaps > 50 || search < 10)
            return makeError(ErrorCode::InvalidArgument, "test-gaps must be 1..50 and search at least 10 frames");
        const Trial& trial = *req.trial;
        const Trajectory& t = trial.markers[req.marker].traj;
        const std::int64_t len = req.gap.size();
        const std::int64_t ctx = std::max<std::int64_t>(len / 2 + 5, 3);
        const auto frames = static_cast<std::int64_t>(t.frameCount());

        // Candidate test-gap starts, nearest to the gap first.
        std::vector<std::int64_t> starts;
        {
            // valid run lengths from each frame forward
            std::vector<std::int64_t> run(static_cast<std::size_t>(frames) + 1, 0);
            for (std::int64_t f = frames - 1; f >= 0; --f)
                run[static_cast<std::size_t>(f)] = t.isValid(f) ? run[static_cast<std::size_t>(f) + 1] + 1 : 0;
            for (std::int64_t s = ctx; s + len + ctx <= frames; ++s) {
                if (run[static_cast<std::size_t>(s - ctx)] < len + 2 * ctx)
                    continue;
                const std::int64_t dist = s < req.gap.begin ? req.gap.begin - (s + len) : s - req.gap.end;
                if (dist < 0 || dist > search)
                    continue;
                starts.push_back(s);
            }
            std::stable_sort(starts.begin(), starts.end(), [&](std::int64_t a, std::int64_t b) {
                return std::llabs(a - req.gap.begin) < std::llabs(b - req.gap.begin);
            });
        }
        std::vector<FrameRange> tests;
        for (const std::int64_t s : starts) {
            const FrameRange r { s, s + len };
            if (std::none_of(tests.begin(), tests.end(), [&](const FrameRange& o) { return o.overlaps(r); }))
                tests.push_back(r);
            if (static_cast<std::int64_t>(tests.size()) >= testGaps)
                break;
        }
        if (tests.empty())
            return makeError(ErrorCode::NotEnoughContext,
                             "no complete stretch of " + std::to_string(len + 2 * ctx)
                                 + " frames near the gap to test methods on");

        Trial work = fillutil::workingCopy(trial);
        Trajectory& wt = work.markers[req.marker].traj;

        const FillRegistry& reg = builtinFillMethods();
        std::string bestId;
        double bestErr = std::numeric_limits<double>::infinity();
        FillOutcome bestOutcome;
        for (const auto& method : reg.methods()) {
            if (method->id() == "auto" || method->id() == "lagrange")
                continue;
            double sum = 0.0;
            std::size_t count = 0;
            bool ok = true;
            for (const FrameRange& r : tests) {
                for (std::int64_t f = r.begin; f < r.end; ++f)
                    wt.valid[static_cast<std::size_t>(f)] = 0;
                FillRequest tr { &work, req.marker, r, {} };
                auto res = method->fill(tr);
                for (std::int64_t f = r.begin; f < r.end; ++f)
                    wt.valid[static_cast<std::size_t>(f)] = 1;
                if (!res) {
                    ok = false;
                    break;
                }
                for (std::size_t i = 0; i < static_cast<std::size_t>(len); ++i) {
                    const auto f = static_cast<std::size_t>(r.begin) + i;
                    sum += std::hypot(res->patch.x[i] - t.x[f], res->patch.y[i] - t.y[f], res->patch.z[i] - t.z[f]);
                    ++count;
                }
            }
            if (!ok || count == 0)
                continue;
            const double err = sum / static_cast<double>(count);
            if (!(err < bestErr))
                continue;
            FillRequest real { &trial, req.marker, req.gap, {} };
            auto res = method->fill(real);
            if (!res)
                continue;
            bestErr = err;
            bestId = method->id();
            bestOutcome = std::move(res).value();
        }
        if (bestId.empty())
            return makeError(ErrorCode::Refused, "no method could fill both the test gaps and the gap");
        // Report in mm whatever the point units.
        const double toMm = trial.units == "m" ? 1000.0 : trial.units == "cm" ? 10.0 : 1.0;
        const char* unit = (trial.units == "m" || trial.units == "cm" || trial.units == "mm") ? "mm" : trial.units.c_str();
        char buf[160];
        std::snprintf(buf, sizeof buf, "auto: %s, %.2f %s on %zu test gap%s", bestId.c_str(), bestErr * toMm, unit,
                      tests.size(), tests.size() == 1 ? "" : "s");
        const std::string innerNote = bestOutcome.note;
        bestOutcome.note = buf;
        if (!innerNote.empty())
            bestOutcome.note += " (" + innerNote + ")";
        bestOutcome.chosenMethod = bestId;
        return bestOutcome;
    }
};

} // namespace

std::unique_ptr<FillMethod> makeAutoFill()
{
    return std::make_unique<AutoFill>();
}

} // namespace trajfill
