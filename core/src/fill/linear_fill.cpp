// SPDX-License-Identifier: GPL-3.0-or-later
// The founding paper's linear interpolation: the straight line between the two frames
// bounding the gap, per coordinate.
#include "fill/fill_util.h"
#include "fill/methods.h"

namespace trajfill {
namespace {

class LinearFill final : public FillMethod
{
public:
    std::string id() const override { return "linear"; }
    std::string displayName() const override { return "Linear"; }
    std::string description() const override
    {
        return "Straight line between the last valid frame before the gap and the first valid frame after it.";
    }
    FillRequirements requirements(const ParamValues&, std::int64_t) const override { return { 1, 1, 0 }; }

    Result<FillOutcome> fill(const FillRequest& req) const override
    {
        if (auto st = fillutil::checkRequest(req); !st)
            return st.error();
        const Trajectory& t = req.trial->markers.at(req.marker).traj;
        const std::int64_t a = req.gap.begin - 1;
        const std::int64_t b = req.gap.end;
        if (auto st = fillutil::checkBoundingFrames(t, req.gap); !st)
            return st.error();
        const auto n = static_cast<std::size_t>(req.gap.size());
        std::vector<double> x(n), y(n), z(n);
        const double h = static_cast<double>(b - a);
        const auto ia = static_cast<std::size_t>(a), ib = static_cast<std::size_t>(b);
        for (std::size_t i = 0; i < n; ++i) {
            const double s = static_cast<double>(req.gap.begin + static_cast<std::int64_t>(i) - a) / h;
            x[i] = t.x[ia] + s * (t.x[ib] - t.x[ia]);
            y[i] = t.y[ia] + s * (t.y[ib] - t.y[ia]);
            z[i] = t.z[ia] + s * (t.z[ib] - t.z[ia]);
        }
        FillOutcome out;
        out.patch = TrajectoryPatch::filled(req.marker, req.gap, std::move(x), std::move(y), std::move(z));
        out.contextFrames = { a, b };
        out.chosenMethod = id();
        return out;
    }
};

} // namespace

std::unique_ptr<FillMethod> makeLinearFill()
{
    return std::make_unique<LinearFill>();
}

} // namespace trajfill
