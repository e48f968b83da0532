// SPDX-License-Identifier: GPL-3.0-or-later
// Pattern fill (Vicon): the target's straight line across the gap plus the donor's deviation
// from its own straight line across the same frames,
//   p(t) = L_p(t) + (d(t) - L_d(t)),   L_x(t) = x(t0) + s (x(t1) - x(t0)).
// The donor must be valid at t0, t1 and every frame between. Automatic choice: among the
// physical markers valid there, the one whose distance to the target varies least over the
// context around the gap (max(10, gap) valid frames each side).
#include "fill/fill_util.h"
#include "fill/methods.h"

#include <trajfill/fill/donors.h>

#include <limits>

namespace trajfill {
namespace {

using namespace fillutil;

class PatternFill final : public FillMethod
{
public:
    std::string id() const override { return "pattern"; }
    std::string displayName() const override { return "Pattern (one donor)"; }
    std::string description() const override
    {
        return "Straight line across the gap plus a donor marker's deviation from its own straight line "
               "(Vicon pattern fill). The donor must be seen throughout the gap.";
    }
    std::vector<ParamSpec> parameters() const override
    {
        return { { "donor", "Donor marker", ParamSpec::Kind::Marker, "auto", 0, 0, {},
            "The marker whose motion the fill follows; auto = the one whose distance to the target "
            "varies least around the gap." } };
    }
    FillRequirements requirements(const ParamValues&, std::int64_t) const override { return { 1, 1, 1 }; }

    Result<FillOutcome> fill(const FillRequest& req) const override
    {
        if (auto st = checkRequest(req); !st)
            return st.error();
        const Trial& trial = *req.trial;
        const Trajectory& t = trial.markers[req.marker].traj;
        const std::int64_t t0 = req.gap.begin - 1, t1 = req.gap.end;
        if (auto st = checkBoundingFrames(t, req.gap); !st)
            return st.error();

        const std::string donorText = req.params.text("donor", "auto");
        std::size_t donor = 0;
        std::string why;
        if (donorText.empty() || donorText == "auto") {
            auto d = chooseDonor(trial, req.marker, req.gap);
            if (!d)
                return d.error();
            donor = *d;
            why = "auto";
        } else {
            auto d = markerByLabel(trial, donorText);
            if (!d)
                return makeError(ErrorCode::InvalidArgument, "donor: " + d.error().message);
            donor = *d;
            if (donor == req.marker)
                return makeError(ErrorCode::InvalidArgument, "the donor must be another marker than the target");
            const Trajectory& dt = trial.markers[donor].traj;
            if (auto miss = firstMissingRun(trial, dt, t0, t1 + 1); !miss.empty())
                return makeError(ErrorCode::NotEnoughDonors, "donor " + donorText + " is missing in " + miss);
        }
        const Trajectory& d = trial.markers[donor].traj;
        const auto n = static_cast<std::size_t>(req.gap.size());
        const double h = static_cast<double>(t1 - t0);
        const std::vector<double>* tc[3] = { &t.x, &t.y, &t.z };
        const std::vector<double>* dc[3] = { &d.x, &d.y, &d.z };
        const auto i0 = static_cast<std::size_t>(t0), i1 = static_cast<std::size_t>(t1);
        std::vector<double> out[3];
        for (int c = 0; c < 3; ++c) {
            out[c].resize(n);
            const auto& p = *tc[c];
            const auto& q = *dc[c];
            for (std::size_t i = 0; i < n; ++i) {
                const double s = static_cast<double>(i + 1) / h;
                const double lp = p[i0] + s * (p[i1] - p[i0]);
                const double ld = q[i0] + s * (q[i1] - q[i0]);
                out[c][i] = lp + (q[i0 + 1 + i] - ld);
            }
        }
        if (!allFinite(out[0]) || !allFinite(out[1]) || !allFinite(out[2]))
            return makeError(ErrorCode::Refused, "the donor has non-finite coordinates in the gap");
        FillOutcome o = makeOutcome(req, std::move(out[0]), std::move(out[1]), std::move(out[2]), { t0, t1 }, id());
        o.donors = { donor };
        o.note = "donor " + trial.markers[donor].label + (why.empty() ? "" : " (" + why + ")");
        return o;
    }

    /// The automatic donor, or why there is none.
    static Result<std::size_t> chooseDonor(const Trial& trial, std::size_t target, FrameRange gap)
    {
        const Trajectory& t = trial.markers[target].traj;
        const std::int64_t t0 = gap.begin - 1, t1 = gap.end;
        const auto window = contextWindow(t, gap, std::max<std::int64_t>(10, gap.size()));
        double best = std::numeric_limits<double>::infinity(), bestMean = 0.0;
        std::size_t bestIndex = trial.markers.size();
        for (const std::size_t m : physicalMarkers(trial)) {
            if (m == target || !validThroughout(trial.markers[m].traj, t0, t1 + 1))
                continue;
            const auto s = distanceStats(t, trial.markers[m].traj, window);
            if (s.count < 3)
                continue;
            if (s.sd < best || (s.sd == best && s.mean < bestMean)) {
                best = s.sd;
                bestMean = s.mean;
                bestIndex = m;
            }
        }
        if (bestIndex == trial.markers.size())
            return makeError(
                ErrorCode::NotEnoughDonors, "no other marker is seen throughout " + framesText(trial, t0, t1 + 1));
        return bestIndex;
    }
};

} // namespace

std::unique_ptr<FillMethod> makePatternFill()
{
    return std::make_unique<PatternFill>();
}

} // namespace trajfill
