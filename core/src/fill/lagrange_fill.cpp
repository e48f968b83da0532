// SPDX-License-Identifier: GPL-3.0-or-later
// The founding paper's Lagrange interpolation (degrees 2 and 5 and any degree 1..9) and QTM's
// "Polynomial" gap fill (the cubic through 2 frames before and 2 after the gap).
//
// Node rule: n+1 nodes are the nearest valid frames on each side of the gap, split as evenly
// as the count allows (degree 5: 3 before + 3 after). An odd node count (even degree) cannot
// split evenly: `split` = "average" (default) evaluates both asymmetric variants (one more node
// before / one more after) and averages them, so neither side is favoured; "more-before" and
// "more-after" use one variant. With `stride` s the k-th node on a side sits k*s frames from
// the gap edge; a missing node frame steps outward to the next valid frame. Polynomials are
// evaluated in the barycentric form with frame indexes as abscissae.
#include "fill/fill_util.h"
#include "fill/interp.h"
#include "fill/methods.h"

#include <algorithm>

namespace trajfill {
namespace {

using namespace fillutil;

class LagrangeFill final : public FillMethod
{
public:
    /// fixedDegree = 0: the degree is a parameter.
    LagrangeFill(std::string id, std::string name, int fixedDegree)
        : m_id(std::move(id))
        , m_name(std::move(name))
        , m_fixedDegree(fixedDegree)
    {
    }

    std::string id() const override { return m_id; }
    std::string displayName() const override { return m_name; }
    std::string description() const override
    {
        if (m_id == "polynomial")
            return "The cubic through the 2 valid frames before and the 2 after the gap (QTM's default "
                   "\"Polynomial\" fill); a missing node steps outward to the next valid frame.";
        return "Lagrange interpolating polynomial through the nearest valid frames on each side of the gap, "
               "split evenly (degree 5: 3 before + 3 after; even degrees average the two asymmetric node "
               "sets unless told otherwise); optional stride between nodes.";
    }

    std::vector<ParamSpec> parameters() const override
    {
        std::vector<ParamSpec> p;
        if (m_fixedDegree == 0)
            p.push_back({ "degree", "Degree", ParamSpec::Kind::Int, "5", 1, 9, {},
                "Polynomial degree; it uses degree + 1 node frames." });
        if (m_id != "polynomial") {
            p.push_back({ "stride", "Node stride", ParamSpec::Kind::Int, "1", 1, 20, {},
                "Frames between consecutive nodes on each side of the gap." });
            // An even fixed degree has an odd node count; a fixed odd degree splits evenly and has no choice.
            if (m_fixedDegree == 0 || m_fixedDegree % 2 == 0)
                p.push_back({ "split", "Odd node count", ParamSpec::Kind::Choice, "average", 0, 0,
                    { "average", "more-before", "more-after" },
                    "With an odd node count: average both asymmetric node sets, or put the extra node "
                    "before or after the gap." });
        }
        return p;
    }

    FillRequirements requirements(const ParamValues& params, std::int64_t) const override
    {
        const Config c = config(params);
        const int nodes = c.degree + 1;
        const int lo = nodes / 2, hi = nodes - lo;
        int before = hi, after = hi;
        if (nodes % 2 != 0 && c.split == "more-before")
            after = lo;
        else if (nodes % 2 != 0 && c.split == "more-after")
            before = lo;
        else if (nodes % 2 == 0)
            before = after = lo;
        // Reach in frames when nodes are `stride` apart.
        return { (before - 1) * c.stride + 1, (after - 1) * c.stride + 1, 0 };
    }

    Result<FillOutcome> fill(const FillRequest& req) const override
    {
        if (auto st = checkRequest(req); !st)
            return st.error();
        const Config c = config(req.params);
        if (c.degree < 1 || c.degree > 9)
            return makeError(ErrorCode::InvalidArgument, "degree must be between 1 and 9");
        if (c.stride < 1 || c.stride > 20)
            return makeError(ErrorCode::InvalidArgument, "stride must be between 1 and 20");
        if (c.split != "average" && c.split != "more-before" && c.split != "more-after")
            return makeError(ErrorCode::InvalidArgument, "split must be average, more-before or more-after");
        const Trajectory& t = req.trial->markers[req.marker].traj;
        const int nodes = c.degree + 1;
        const int lo = nodes / 2, hi = nodes - lo;

        // Node sets to evaluate: (before, after) counts.
        std::vector<std::pair<int, int>> variants;
        if (nodes % 2 == 0)
            variants = { { lo, lo } };
        else if (c.split == "more-before")
            variants = { { hi, lo } };
        else if (c.split == "more-after")
            variants = { { lo, hi } };
        else
            variants = { { hi, lo }, { lo, hi } };
        int needBefore = 0, needAfter = 0;
        for (auto [b, a] : variants) {
            needBefore = std::max(needBefore, b);
            needAfter = std::max(needAfter, a);
        }
        const auto before = validBefore(t, req.gap.begin, needBefore, c.stride);
        const auto after = validAfter(t, req.gap.end, needAfter, c.stride);
        if (static_cast<int>(before.size()) < needBefore)
            return notEnoughContext(needBefore, before.size(), "before");
        if (static_cast<int>(after.size()) < needAfter)
            return notEnoughContext(needAfter, after.size(), "after");

        const auto n = static_cast<std::size_t>(req.gap.size());
        std::vector<double> out[3];
        for (auto& o : out)
            o.assign(n, 0.0);
        std::vector<std::int64_t> used;
        for (auto [nb, na] : variants) {
            std::vector<std::int64_t> frames;
            for (int k = nb - 1; k >= 0; --k)
                frames.push_back(before[static_cast<std::size_t>(k)]);
            for (int k = 0; k < na; ++k)
                frames.push_back(after[static_cast<std::size_t>(k)]);
            std::vector<double> xs;
            // Abscissae relative to the gap start keep the weights well scaled.
            for (auto f : frames)
                xs.push_back(static_cast<double>(f - req.gap.begin));
            const auto ws = interp::barycentricWeights(xs);
            const std::vector<double>* coord[3] = { &t.x, &t.y, &t.z };
            for (int d = 0; d < 3; ++d) {
                std::vector<double> ys;
                for (auto f : frames)
                    ys.push_back((*coord[d])[static_cast<std::size_t>(f)]);
                for (std::size_t i = 0; i < n; ++i)
                    out[d][i] += interp::barycentricEval(xs, ws, ys, static_cast<double>(i))
                        / static_cast<double>(variants.size());
            }
            used.insert(used.end(), frames.begin(), frames.end());
        }
        std::sort(used.begin(), used.end());
        used.erase(std::unique(used.begin(), used.end()), used.end());
        if (!allFinite(out[0]) || !allFinite(out[1]) || !allFinite(out[2]))
            return makeError(ErrorCode::Refused, "the polynomial is not finite at some gap frame");
        FillOutcome o =
            makeOutcome(req, std::move(out[0]), std::move(out[1]), std::move(out[2]), std::move(used), m_id);
        if (variants.size() == 2)
            o.note = "average of " + std::to_string(hi) + "+" + std::to_string(lo) + " and " + std::to_string(lo) + "+"
                + std::to_string(hi) + " nodes";
        return o;
    }

private:
    struct Config
    {
        int degree = 5;
        int stride = 1;
        std::string split = "average";
    };
    Config config(const ParamValues& p) const
    {
        Config c;
        c.degree = m_fixedDegree ? m_fixedDegree : static_cast<int>(p.integer("degree", 5));
        c.stride = m_id == "polynomial" ? 1 : static_cast<int>(p.integer("stride", 1));
        c.split = m_id == "polynomial" ? "average" : p.text("split", "average");
        return c;
    }

    std::string m_id, m_name;
    int m_fixedDegree = 0;
};

} // namespace

std::unique_ptr<FillMethod> makeLagrangeFill()
{
    return std::make_unique<LagrangeFill>("lagrange", "Lagrange polynomial", 0);
}

std::unique_ptr<FillMethod> makeLagrange2Fill()
{
    return std::make_unique<LagrangeFill>("lagrange2", "Lagrange, degree 2", 2);
}

std::unique_ptr<FillMethod> makeLagrange5Fill()
{
    return std::make_unique<LagrangeFill>("lagrange5", "Lagrange, degree 5", 5);
}

std::unique_ptr<FillMethod> makePolynomialFill()
{
    return std::make_unique<LagrangeFill>("polynomial", "Polynomial (cubic, 2+2 frames)", 3);
}

} // namespace trajfill
