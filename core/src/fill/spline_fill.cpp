// SPDX-License-Identifier: GPL-3.0-or-later
// Piecewise-cubic fills: the not-a-knot cubic spline through a seed window of valid frames
// (Vicon's window rule: floor(gap/2) + 5 valid frames each side, at least 5), and the local
// shape-preserving cubics PCHIP (2 nodes each side) and modified Akima (3 nodes each side).
// The gap is one interval between the last valid frame before it and the first after it.
#include "fill/fill_util.h"
#include "fill/interp.h"
#include "fill/methods.h"

namespace trajfill {
namespace {

using namespace fillutil;

enum class Kind { Spline, Pchip, Makima };

class CubicFill final : public FillMethod
{
public:
    explicit CubicFill(Kind k)
        : m_kind(k)
    {
    }

    std::string id() const override
    {
        switch (m_kind) {
        case Kind::Spline: return "cubic-spline";
        case Kind::Pchip: return "pchip";
        case Kind::Makima: return "makima";
        }
        return {};
    }
    std::string displayName() const override
    {
        switch (m_kind) {
        case Kind::Spline: return "Cubic spline (not-a-knot)";
        case Kind::Pchip: return "PCHIP (shape-preserving cubic)";
        case Kind::Makima: return "Modified Akima (makima)";
        }
        return {};
    }
    std::string description() const override
    {
        switch (m_kind) {
        case Kind::Spline:
            return "Not-a-knot cubic spline through floor(gap/2)+5 valid frames on each side of the gap "
                   "(at least 5 each side; nearest valid frames, earlier gaps skipped).";
        case Kind::Pchip:
            return "Fritsch-Carlson monotone cubic Hermite through the 2 nearest valid frames on each side; "
                   "never overshoots, flattens peaks inside the gap.";
        case Kind::Makima: return "Modified Akima cubic Hermite through the 3 nearest valid frames on each side.";
        }
        return {};
    }

    std::vector<ParamSpec> parameters() const override
    {
        if (m_kind != Kind::Spline)
            return {};
        return { { "window", "Seed frames per side", ParamSpec::Kind::Int, "0", 0, 500, {},
            "Valid frames used on each side; 0 = floor(gap/2) + 5." } };
    }

    FillRequirements requirements(const ParamValues& params, std::int64_t gapLength) const override
    {
        // The frames the method uses when they are there (the spline accepts down to 5).
        const int w = wanted(params, gapLength);
        return { w, w, 0 };
    }

    Result<FillOutcome> fill(const FillRequest& req) const override
    {
        if (auto st = checkRequest(req); !st)
            return st.error();
        const std::int64_t window = req.params.integer("window", 0);
        if (m_kind == Kind::Spline && (window < 0 || window > 500))
            return makeError(ErrorCode::InvalidArgument, "window must be between 0 and 500 frames");
        const Trajectory& t = req.trial->markers[req.marker].traj;
        const int want = wanted(req.params, req.gap.size());
        const int need = m_kind == Kind::Spline ? std::min(want, 5) : want;
        // The spline looks no further than 3 windows out, so a far-away stretch does not shape the fill.
        const std::int64_t reach = m_kind == Kind::Spline ? 3 * static_cast<std::int64_t>(want) : 0;
        const auto before = validBefore(t, req.gap.begin, want, 1, reach);
        const auto after = validAfter(t, req.gap.end, want, 1, reach);
        if (static_cast<int>(before.size()) < need)
            return notEnoughContext(need, before.size(), "before");
        if (static_cast<int>(after.size()) < need)
            return notEnoughContext(need, after.size(), "after");

        std::vector<std::int64_t> frames(before.rbegin(), before.rend());
        frames.insert(frames.end(), after.begin(), after.end());
        const std::size_t k = before.size() - 1; // node index of the last frame before the gap
        std::vector<double> xs;
        for (auto f : frames)
            xs.push_back(static_cast<double>(f - req.gap.begin));
        const auto n = static_cast<std::size_t>(req.gap.size());
        std::vector<double> out[3];
        const std::vector<double>* coord[3] = { &t.x, &t.y, &t.z };
        for (int d = 0; d < 3; ++d) {
            std::vector<double> ys;
            for (auto f : frames)
                ys.push_back((*coord[d])[static_cast<std::size_t>(f)]);
            std::vector<double> s;
            switch (m_kind) {
            case Kind::Spline: s = interp::notAKnotSlopes(xs, ys); break;
            case Kind::Pchip: s = interp::pchipSlopes(xs, ys); break;
            case Kind::Makima: s = interp::makimaSlopes(xs, ys); break;
            }
            out[d].resize(n);
            for (std::size_t i = 0; i < n; ++i)
                out[d][i] = interp::hermite(xs[k], xs[k + 1], ys[k], ys[k + 1], s[k], s[k + 1], static_cast<double>(i));
        }
        if (!allFinite(out[0]) || !allFinite(out[1]) || !allFinite(out[2]))
            return makeError(ErrorCode::Refused, "the curve is not finite at some gap frame");
        FillOutcome o = makeOutcome(req, std::move(out[0]), std::move(out[1]), std::move(out[2]), frames, id());
        if (m_kind == Kind::Spline)
            o.note = std::to_string(before.size()) + "+" + std::to_string(after.size()) + " seed frames";
        return o;
    }

private:
    int wanted(const ParamValues& params, std::int64_t gapLength) const
    {
        switch (m_kind) {
        case Kind::Spline: {
            const std::int64_t w = params.integer("window", 0);
            if (w > 0)
                return static_cast<int>(std::min<std::int64_t>(w, 500));
            return static_cast<int>(std::min<std::int64_t>(gapLength / 2 + 5, 500));
        }
        case Kind::Pchip: return 2;
        case Kind::Makima: return 3;
        }
        return 1;
    }

    Kind m_kind;
};

} // namespace

std::unique_ptr<FillMethod> makeCubicSplineFill()
{
    return std::make_unique<CubicFill>(Kind::Spline);
}

std::unique_ptr<FillMethod> makePchipFill()
{
    return std::make_unique<CubicFill>(Kind::Pchip);
}

std::unique_ptr<FillMethod> makeMakimaFill()
{
    return std::make_unique<CubicFill>(Kind::Makima);
}

} // namespace trajfill
