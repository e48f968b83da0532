// SPDX-License-Identifier: GPL-3.0-or-later
// Rigid-body fill (Vicon, Camargo et al. 2020): at every gap frame t, the donors' best rotation
// (Kabsch, with the reflection fix) from each gap edge t0, t1 to t carries the target's offset
// from the donor centroid at that edge to t; the two predictions are blended linearly across the
// gap, which absorbs slow drift of the target relative to the donors:
//   G_j(t) = R_j (p(t_j) - O(t_j)) + O(t),   p(t) = (1 - s) G_0(t) + s G_1(t).
// Donors: chosen by the user ("donors", at least 3), or automatic: the `count` donor candidates
// seen at both gap edges whose distance to the target varies least around it (non-collinear),
// more while co-occurring gaps leave fewer than 3 of them in some gap frame. Each gap frame uses
// the donors seen there (at least 3), with the edge poses of the same subset.
#include "fill/fill_util.h"
#include "fill/methods.h"

#include <trajfill/fill/donors.h>

#include <Eigen/Dense>
#include <algorithm>

namespace trajfill {
namespace {

using namespace fillutil;

Eigen::Vector3d vec(const Trajectory& t, std::int64_t f)
{
    const auto i = static_cast<std::size_t>(f);
    return { t.x[i], t.y[i], t.z[i] };
}

/// Donor positions at frame f, centred; returns the centroid.
Eigen::Vector3d centred(const Trial& trial, const std::vector<std::size_t>& donors, std::int64_t f, Eigen::MatrixX3d& m)
{
    m.resize(static_cast<Eigen::Index>(donors.size()), 3);
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < donors.size(); ++k) {
        const Eigen::Vector3d p = vec(trial.markers[donors[k]].traj, f);
        m.row(static_cast<Eigen::Index>(k)) = p.transpose();
        c += p;
    }
    c /= static_cast<double>(donors.size());
    m.rowwise() -= c.transpose();
    return c;
}

/// Rotation taking the centred set `from` onto `to` in the least-squares sense.
Eigen::Matrix3d kabsch(const Eigen::MatrixX3d& from, const Eigen::MatrixX3d& to)
{
    const Eigen::Matrix3d h = from.transpose() * to;
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Matrix3d u = svd.matrixU(), v = svd.matrixV();
    Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
    d(2, 2) = (v * u.transpose()).determinant() < 0 ? -1.0 : 1.0;
    return v * d * u.transpose();
}

/// True when the donors span a plane at frame f (not collinear, not coincident).
bool spansPlane(const Trial& trial, const std::vector<std::size_t>& donors, std::int64_t f)
{
    if (donors.size() < 3)
        return false;
    Eigen::MatrixX3d m;
    centred(trial, donors, f, m);
    Eigen::JacobiSVD<Eigen::MatrixX3d> svd(m);
    const auto s = svd.singularValues();
    return s(0) > 1e-9 && s(1) / s(0) > 1e-2;
}

class RigidBodyFill final : public FillMethod
{
public:
    std::string id() const override { return "rigid-body"; }
    std::string displayName() const override { return "Rigid body (3+ donors)"; }
    std::string description() const override
    {
        return "Moves the target with 3 or more donor markers as one rigid body (Kabsch rotation from each "
               "gap edge, blended across the gap).";
    }
    std::vector<ParamSpec> parameters() const override
    {
        return { { "donors", "Donor markers", ParamSpec::Kind::MarkerList, "", 0, 0, {},
                     "At least 3 markers on the same segment; empty = automatic." },
            { "count", "Automatic donors", ParamSpec::Kind::Int, "4", 3, 8, {},
                "How many donors the automatic choice takes." } };
    }
    FillRequirements requirements(const ParamValues&, std::int64_t) const override { return { 1, 1, 3 }; }

    Result<FillOutcome> fill(const FillRequest& req) const override
    {
        if (auto st = checkRequest(req); !st)
            return st.error();
        const Trial& trial = *req.trial;
        const Trajectory& t = trial.markers[req.marker].traj;
        const std::int64_t t0 = req.gap.begin - 1, t1 = req.gap.end;
        if (auto st = checkBoundingFrames(t, req.gap); !st)
            return st.error();

        std::vector<std::size_t> donors;
        const auto chosen = req.params.list("donors");
        bool automatic = chosen.empty() || (chosen.size() == 1 && chosen[0] == "auto");
        if (automatic) {
            const std::int64_t count = req.params.integer("count", 4);
            if (count < 3 || count > 8)
                return makeError(ErrorCode::InvalidArgument, "count must be between 3 and 8");
            auto d = chooseDonors(trial, req.marker, req.gap, static_cast<std::size_t>(count));
            if (!d)
                return d.error();
            donors = std::move(d).value();
        } else {
            if (chosen.size() < 3)
                return makeError(ErrorCode::NotEnoughDonors,
                    "needs at least 3 donor markers; " + std::to_string(chosen.size()) + " given");
            for (const auto& label : chosen) {
                auto d = markerByLabel(trial, label);
                if (!d)
                    return makeError(ErrorCode::InvalidArgument, "donors: " + d.error().message);
                if (*d == req.marker)
                    return makeError(ErrorCode::InvalidArgument, "the target cannot be its own donor");
                const Trajectory& dt = trial.markers[*d].traj;
                if (!dt.isValid(t0) || !dt.isValid(t1))
                    return makeError(ErrorCode::NotEnoughDonors,
                        "donor " + label + " is missing at "
                            + framesText(trial, dt.isValid(t0) ? t1 : t0, (dt.isValid(t0) ? t1 : t0) + 1));
                donors.push_back(*d);
            }
            if (!spansPlane(trial, donors, t0))
                return makeError(ErrorCode::NotEnoughDonors,
                    "the donors are (nearly) in one line at " + framesText(trial, t0, t0 + 1));
        }

        // Frame by frame, the donors seen there (at least 3); the edge poses use the same subset.
        const auto n = static_cast<std::size_t>(req.gap.size());
        std::vector<double> x(n), y(n), z(n);
        const double h = static_cast<double>(t1 - t0);
        std::vector<std::size_t> subset, lastSubset;
        Eigen::MatrixX3d m0, m1, mt;
        Eigen::Vector3d r0, r1;
        std::size_t partial = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const std::int64_t f = req.gap.begin + static_cast<std::int64_t>(i);
            subset.clear();
            for (const std::size_t d : donors)
                if (trial.markers[d].traj.isValid(f))
                    subset.push_back(d);
            if (subset.size() < 3)
                return makeError(ErrorCode::NotEnoughDonors,
                    "only " + std::to_string(subset.size()) + " of the donors are seen at "
                        + framesText(trial, f, f + 1) + "; needs 3");
            if (subset.size() < donors.size())
                ++partial;
            if (subset != lastSubset) {
                r0 = vec(t, t0) - centred(trial, subset, t0, m0);
                r1 = vec(t, t1) - centred(trial, subset, t1, m1);
                lastSubset = subset;
            }
            const Eigen::Vector3d ot = centred(trial, subset, f, mt);
            const Eigen::Vector3d g0 = kabsch(m0, mt) * r0 + ot;
            const Eigen::Vector3d g1 = kabsch(m1, mt) * r1 + ot;
            const double s = static_cast<double>(f - t0) / h;
            const Eigen::Vector3d p = (1.0 - s) * g0 + s * g1;
            x[i] = p.x();
            y[i] = p.y();
            z[i] = p.z();
        }
        if (!allFinite(x) || !allFinite(y) || !allFinite(z))
            return makeError(ErrorCode::Refused, "the donors give non-finite positions in the gap");
        FillOutcome o = makeOutcome(req, std::move(x), std::move(y), std::move(z), { t0, t1 }, id());
        o.donors = donors;
        o.note = "donors ";
        for (std::size_t k = 0; k < donors.size(); ++k)
            o.note += (k ? "," : "") + trial.markers[donors[k]].label;
        if (automatic)
            o.note += " (auto)";
        if (partial)
            o.note += ", fewer donors in " + std::to_string(partial) + " frame" + (partial == 1 ? "" : "s");
        return o;
    }

    static Result<std::vector<std::size_t>> chooseDonors(
        const Trial& trial, std::size_t target, FrameRange gap, std::size_t count)
    {
        const Trajectory& t = trial.markers[target].traj;
        const std::int64_t t0 = gap.begin - 1, t1 = gap.end;
        const auto window = contextWindow(t, gap, std::max<std::int64_t>(10, gap.size()));
        struct Cand
        {
            double sd, mean;
            std::size_t m;
        };
        std::vector<Cand> cands;
        for (const std::size_t m : physicalMarkers(trial)) {
            const Trajectory& d = trial.markers[m].traj;
            if (m == target || !d.isValid(t0) || !d.isValid(t1))
                continue;
            const auto s = distanceStats(t, d, window);
            if (s.count < 3)
                continue;
            // Donors missing inside the gap rank after every complete one.
            std::int64_t missing = 0;
            for (std::int64_t f = gap.begin; f < gap.end; ++f)
                missing += d.isValid(f) ? 0 : 1;
            cands.push_back({ missing > 0 ? 1e12 + s.sd : s.sd, s.mean, m });
        }
        std::sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) {
            if (a.sd != b.sd)
                return a.sd < b.sd;
            if (a.mean != b.mean)
                return a.mean < b.mean;
            return a.m < b.m;
        });
        // The fewest seen in any gap frame, for the chosen set.
        auto leastSeen = [&](const std::vector<std::size_t>& set) {
            std::size_t least = set.size();
            for (std::int64_t f = gap.begin; f < gap.end; ++f) {
                std::size_t seen = 0;
                for (const std::size_t d : set)
                    seen += trial.markers[d].traj.isValid(f) ? 1 : 0;
                least = std::min(least, seen);
            }
            return least;
        };
        std::vector<std::size_t> donors;
        for (const auto& c : cands) {
            // `count` donors, more (up to 8) while co-occurring gaps leave fewer than 3 in some frame.
            if (donors.size() >= count && (leastSeen(donors) >= 3 || donors.size() >= 8))
                break;
            donors.push_back(c.m);
            // The third donor must lift the set off a line.
            if (donors.size() == 3 && !spansPlane(trial, donors, t0))
                donors.pop_back();
        }
        if (donors.size() < 3)
            return makeError(ErrorCode::NotEnoughDonors,
                "needs 3 markers (not in one line) seen at " + framesText(trial, t0, t0 + 1) + " and "
                    + framesText(trial, t1, t1 + 1) + "; found " + std::to_string(donors.size()));
        return donors;
    }
};

} // namespace

std::unique_ptr<FillMethod> makeRigidBodyFill()
{
    return std::make_unique<RigidBodyFill>();
}

} // namespace trajfill
