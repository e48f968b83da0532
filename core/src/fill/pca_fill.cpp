// SPDX-License-Identifier: GPL-3.0-or-later
// Multi-marker PCA reconstruction after Gloersen & Federolf 2016 (PredictMissingMarkers), with its
// defaults (weight scale 200 mm, target weight 0.02, distal threshold 0.5, 99 % cumulative singular
// values), made to work on long trials with co-occurring gaps. Two methods share this code:
//   pca        trained on every usable frame within `window` frames of the gap;
//   local-pca  the same, with each training frame weighted by how close its donor pose is to the
//              poses at the gap's edges (Gaussian in the mean marker distance), so a heel strike is
//              reconstructed mostly from heel strikes (after Kieu et al. 2022's locally weighted PCA;
//              see docs/fill-methods.md for what is and is not taken from that paper).
// Steps (docs/fill-methods.md, "PCA"):
//  1. Donors: every donor candidate (role Marker, trajfill/model/roles.h) seen in at least one gap
//     frame; gapped donors (missing somewhere in the gap) farther than distal-threshold x the mean
//     distance are left out, and so are markers whose weight (step 4) is below 1e-4.
//  2. Training frames: frames of the window, outside the gap, where the target and every donor are
//     valid (at most `max-train`, evenly strided). If there are too few, the donor missing most
//     often there is dropped, and again, down to 3 donors.
//  3. Local frame (`frame-markers`, 6 by default): per frame, the markers are expressed in a frame
//     fitted to the "frame markers", the donors seen in every gap frame ("anchors") whose distance to
//     the target varies least: their centroid is subtracted and the least-squares rotation onto their
//     pose in the first training frame (Umeyama 1991, without scaling) is applied. The trunk's and
//     the limbs' turning is then no longer variance the linear model has to explain. With fewer than
//     3 such markers, nearly collinear ones, or `frame-markers` 0, only the anchors' centroid is
//     subtracted.
//  4. Columns z-scored with the training mean and population SD and weighted exp(-d^2/(2 s^2))
//     (d = mean distance to the target; the target's own columns get the target weight).
//  5. Gap frames are grouped by which donors are missing there (the co-occurring gaps). For each
//     group the target's and the missing donors' columns are zeroed together and reconstructed in
//     one step ("all markers missing in a frame reconstructed together", Gloersen & Federolf's R1
//     applied per frame group, with R2's per-target weights):
//       reference: T = V_N0' V_N, x = x0 V_N0 T V_N'  (V_N0 from the covariance with G zeroed);
//       least-squares: s = argmin || x_obs - s V_N,obs' ||, x = s V_N'  (exact on rank-k data).
//  6. Continuity correction (Tits et al. 2018, on by default, `edge-correction`): the nearest
//     training frames before and after the gap are reconstructed the same way; the offsets
//     measured - reconstructed there are blended linearly across the gap and added.
//  7. Distance constraints (on by default for local-pca, `distance-constraint`; after the soft-skeleton
//     "space constraint" of Tits et al. 2018, here as a least-squares compromise rather than a
//     projection): the fill keeps the target's distance to the donors that move most rigidly with it
//     (see constrainDistances()).
// Cost per gap: O(n_train p^2 + p^3) for p = 3 x (donors + 1) columns, independent of trial length.
// Decompositions are kept per thread with the training data they came from (compared exactly), so
// the test gaps of `auto` (all punched at once, hence the same training frames) share one.
#include "fill/fill_util.h"
#include "fill/methods.h"

#include <trajfill/fill/donors.h>
#include <trajfill/fill/work_count.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <list>
#include <map>
#include <unordered_map>

namespace trajfill {
namespace {

using namespace fillutil;

/// Number of axes reaching `fraction` of the singular-value sum (eigenvalues ascending, as Eigen
/// returns them; singular values are their square roots).
int componentsNeeded(const Eigen::VectorXd& ev, double fraction)
{
    const Eigen::Index n = ev.size();
    double total = 0.0;
    for (Eigen::Index i = 0; i < n; ++i)
        total += std::sqrt(std::max(0.0, ev(i)));
    double acc = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
        acc += std::sqrt(std::max(0.0, ev(n - 1 - i)));
        if (total <= 0.0 || acc >= fraction * total)
            return static_cast<int>(i + 1);
    }
    return static_cast<int>(n);
}

/// A decomposition: principal axes by decreasing eigenvalue, and the eigenvalues.
struct Axes
{
    Eigen::MatrixXd vectors; ///< columns = axes, strongest first
    Eigen::VectorXd values; ///< ascending (as computed)
};

Axes decompose(const Eigen::MatrixXd& cov)
{
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(cov);
    Axes a;
    a.values = es.eigenvalues();
    a.vectors = es.eigenvectors().rowwise().reverse();
    return a;
}

/// Per-thread cache of recent decompositions. An entry holds the weighted training rows (and the
/// frame weights of local-pca, and the zeroed columns of a reference-variant decomposition) it was
/// computed from, compared exactly (bit for bit), so a hit returns what decomposing again would:
/// repeated fills on the same training data (auto's test gaps, all punched at once) decompose once
/// and also skip the covariance product. Training matrices above kMaxCachedTrain values are not
/// kept (a copy would cost more memory than it saves time); they are decomposed every time.
class AxesCache
{
public:
    static constexpr Eigen::Index kMaxCachedTrain = Eigen::Index(1) << 20;

    struct Entry
    {
        int kind = 0; ///< 1 pca, 2 local-pca
        Eigen::MatrixXd train; ///< the weighted training rows
        Eigen::VectorXd frameWeights; ///< local-pca only
        std::vector<Eigen::Index> zeroed; ///< reference variant: columns zeroed in the covariance
        Eigen::MatrixXd cov; ///< the covariance decomposed
        Axes axes;
    };

    /// The entry for these inputs, or nullptr. A hit becomes the most recently used entry.
    const Entry* find(int kind, const Eigen::Ref<const Eigen::MatrixXd>& train, const Eigen::VectorXd* fw,
        const std::vector<Eigen::Index>& zeroed)
    {
        for (auto it = m_entries.begin(); it != m_entries.end(); ++it) {
            const Entry& e = *it;
            if (e.kind != kind || e.zeroed != zeroed || e.train.rows() != train.rows()
                || e.train.cols() != train.cols())
                continue;
            if (fw && (e.frameWeights.size() != fw->size() || !sameBits(e.frameWeights.data(), fw->data(), fw->size())))
                continue;
            bool same = true; // column by column: `train` may be a block of a taller matrix
            for (Eigen::Index c = 0; same && c < train.cols(); ++c)
                same = sameBits(e.train.col(c).data(), train.col(c).data(), train.rows());
            if (!same)
                continue;
            m_entries.splice(m_entries.begin(), m_entries, it);
            return &m_entries.front();
        }
        return nullptr;
    }

    /// Keeps a new entry (when small enough) and returns it; the least recently used of 8 goes.
    /// (Least recently used, not oldest: auto's test gaps each add local-pca decompositions, which
    /// differ per test gap, and must not push out the pca one all of them share.)
    const Entry& put(Entry e)
    {
        if (e.train.size() > kMaxCachedTrain) {
            m_uncached = std::move(e);
            return m_uncached;
        }
        if (m_entries.size() >= 8)
            m_entries.pop_back();
        m_entries.push_front(std::move(e));
        return m_entries.front();
    }

private:
    static bool sameBits(const double* a, const double* b, Eigen::Index n)
    {
        return std::memcmp(a, b, static_cast<std::size_t>(n) * sizeof(double)) == 0;
    }
    std::list<Entry> m_entries; ///< most recently used first
    Entry m_uncached;
};

AxesCache& axesCache()
{
    thread_local AxesCache cache;
    return cache;
}

/// Positions of the local-frame markers in one frame (at most 12: fixed capacity, no allocation).
using FramePoints = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 12>;

/// Step 3's per-frame centroid and rotation onto the reference pose, kept for the frames one set of
/// frame markers (by marker index) and one reference pose were last used with. An entry is used only
/// when the frame markers' positions in that frame are exactly those it was computed from, so an
/// edited trial or another trial never gets a stale rotation.
class RotationCache
{
public:
    struct Pose
    {
        FramePoints points;
        Eigen::Vector3d centroid;
        Eigen::Matrix3d rotation;
    };
    void use(const std::vector<std::size_t>& markers, const FramePoints& reference)
    {
        for (auto it = m_sets.begin(); it != m_sets.end(); ++it)
            if (it->markers == markers && it->reference.cols() == reference.cols() && it->reference == reference) {
                m_sets.splice(m_sets.begin(), m_sets, it); // most recently used first
                return;
            }
        if (m_sets.size() >= kMaxSets)
            m_sets.pop_back();
        m_sets.push_front({ markers, reference, {} });
    }
    const Pose& pose(std::int64_t frame, const FramePoints& points)
    {
        Set& set = m_sets.front();
        auto it = set.poses.find(frame);
        if (it != set.poses.end() && it->second.points == points)
            return it->second;
        if (it == set.poses.end() && set.poses.size() >= kMaxFrames)
            set.poses.clear();
        Pose p;
        p.points = points;
        p.centroid = points.rowwise().mean();
        FramePoints q = points;
        q.colwise() -= p.centroid;
        p.rotation = rotationOnto(set.reference, q);
        return set.poses.insert_or_assign(frame, std::move(p)).first->second;
    }

private:
    struct Set
    {
        std::vector<std::size_t> markers;
        FramePoints reference;
        std::unordered_map<std::int64_t, Pose> poses;
    };
    static constexpr std::size_t kMaxSets = 8; ///< auto tests a marker and its neighbours in turn
    static constexpr std::size_t kMaxFrames = 4096; ///< per set
    /// The rotation taking the centred pose q onto the reference in the least-squares sense:
    /// the R maximising trace(R' H), H = reference q' (Kabsch; Umeyama 1991 without scaling),
    /// a reflection turned into the nearest rotation.
    static Eigen::Matrix3d rotationOnto(const FramePoints& reference, const FramePoints& q)
    {
        const Eigen::Matrix3d h = reference * q.transpose();
        const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
        Eigen::Vector3d sign(1.0, 1.0, 1.0);
        if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0)
            sign(2) = -1.0;
        return svd.matrixU() * sign.asDiagonal() * svd.matrixV().transpose();
    }
    std::list<Set> m_sets;
};

RotationCache& rotationCache()
{
    thread_local RotationCache cache;
    return cache;
}

struct PcaOptions
{
    double sigma = 200.0;
    double targetWeight = 0.02;
    double distal = 0.5;
    double minCum = 0.99;
    bool edgeCorrection = true;
    bool leastSquares = true;
    std::int64_t window = 0; ///< frames each side of the gap; 0 = whole trial
    std::int64_t maxTrain = 0; ///< training frames at most (evenly strided); 0 = no limit
    bool local = false;
    double minWeight = 1e-4; ///< donors with a smaller weight are left out
    double bandwidth = 0.5; ///< local-pca: Gaussian width, in units of the median pose distance
    bool distanceConstraint = false;
    int partners = 6; ///< distance constraints: how many of the most rigid donors
    int frameMarkers = 6; ///< local frame: how many of the most rigid anchors; 0 = world axes
    double unitsPerMm = 1.0;
};

/// One donor as a distance constraint: its positions and the target-donor distance at both gap edges.
struct Partner
{
    const Trajectory* traj;
    double d0, d1; ///< distance at the frame before and after the gap
    double sd; ///< SD of the distance over the window's distance frames (step 1)
};

/// Step 7: at every gap frame f (at s in [0, 1] between the edge frames), the fill p0 moves to the
/// p that minimises
///   |p - p0|^2 / s_p^2 + sum_r (|p - P_r(f)| - d_r(s))^2 / s_r^2,
/// d_r(s) = (1 - s) d_r0 + s d_r1 the distance to partner r interpolated between the edges, s_r
/// its SD over the training window (at least 0.2 mm). s_p is twice the RMS of the reconstruction's misfit at the
/// two edges (at least 0.3 mm): where the model missed the measured edges by much, the distances
/// count for more; where it met them, the fill hardly moves. Five Gauss-Newton steps per frame
/// (3 unknowns). Tuned on the development trials (docs/fill-methods.md).
void constrainDistances(std::vector<double> (&out)[3], const std::vector<Partner>& partners, std::int64_t gapBegin,
    std::int64_t edgeBefore, std::int64_t edgeAfter, double edgeMisfitRms, double unitsPerMm)
{
    if (partners.empty())
        return;
    const double sp = std::max(0.3 * unitsPerMm, 2.0 * edgeMisfitRms);
    const double wp = 1.0 / (sp * sp);
    for (std::size_t i = 0; i < out[0].size(); ++i) {
        const std::int64_t f = gapBegin + static_cast<std::int64_t>(i);
        const double s = static_cast<double>(f - edgeBefore) / static_cast<double>(edgeAfter - edgeBefore);
        const Eigen::Vector3d p0(out[0][i], out[1][i], out[2][i]);
        Eigen::Vector3d p = p0;
        for (int step = 0; step < 5; ++step) {
            Eigen::Matrix3d h = Eigen::Matrix3d::Identity() * wp;
            Eigen::Vector3d g = (p - p0) * wp;
            for (const auto& r : partners) {
                const Vec3 q = at(*r.traj, f);
                const Eigen::Vector3d v = p - Eigen::Vector3d(q[0], q[1], q[2]);
                const double dist = v.norm();
                if (!(dist > 1e-9))
                    continue;
                const Eigen::Vector3d u = v / dist;
                const double wr = 1.0 / (r.sd * r.sd);
                h += wr * (u * u.transpose());
                g += wr * (dist - ((1.0 - s) * r.d0 + s * r.d1)) * u;
            }
            p -= h.ldlt().solve(g);
        }
        for (int d = 0; d < 3; ++d)
            out[d][i] = p(d);
    }
}

class PcaFill final : public FillMethod
{
public:
    explicit PcaFill(bool local)
        : m_local(local)
    {
    }

    std::string id() const override { return m_local ? "local-pca" : "pca"; }
    std::string displayName() const override
    {
        return m_local ? "Local PCA (pose-weighted)" : "PCA (Gloersen & Federolf 2016)";
    }
    std::string description() const override
    {
        return m_local ? "Weighted PCA of the other markers trained mostly on frames whose pose is like the "
                         "pose at the gap's edges, so each phase of a movement is reconstructed from the same phase."
                       : "Reconstructs the marker from the other markers' movement patterns (weighted principal "
                         "component analysis of the frames near the gap where all are seen).";
    }
    std::vector<ParamSpec> parameters() const override
    {
        std::vector<ParamSpec> p {
            { "weight-scale", "Weight scale (mm)", ParamSpec::Kind::Double, "200", 1, 10000, {},
                "Markers this far from the target get weight exp(-1/2)." },
            { "target-weight", "Target weight", ParamSpec::Kind::Double, "0.02", 0.0001, 1, {},
                "Weight of the gapped marker's own columns." },
            { "distal-threshold", "Distal threshold", ParamSpec::Kind::Double, "0.5", 0, 10, {},
                "Donors missing somewhere in the gap and farther than this times the mean distance are left out." },
            { "min-cum-sv", "Cumulative singular values", ParamSpec::Kind::Double, "0.99", 0.5, 1, {},
                "Fraction of the singular-value sum the kept components reach." },
            { "variant", "Reconstruction", ParamSpec::Kind::Choice, "least-squares", 0, 0,
                { "least-squares", "reference" },
                "reference = Gloersen & Federolf's T = V_N0' V_N; least-squares = scores fitted to the seen "
                "markers (exact on low-rank data)." },
            { "window", "Training window (frames)", ParamSpec::Kind::Int, "1500", 0, 10000000, {},
                "Frames each side of the gap the training frames come from; 0 = the whole trial." },
            { "min-weight", "Smallest donor weight", ParamSpec::Kind::Double, m_local ? "0.01" : "0.0001", 0, 0.5, {},
                "Donors whose distance weight is below this are left out (fewer columns, faster)." },
            { "max-train", "Training frames at most", ParamSpec::Kind::Int, "300", 0, 10000000, {},
                "More usable frames are thinned evenly to this many; 0 = no limit." },
            { "edge-correction", "Edge correction", ParamSpec::Kind::Bool, "true", 0, 0, {},
                "Add a linear ramp so the fill meets the measured data at both gap edges (Tits et al. "
                "2018); off = Gloersen & Federolf's reconstruction unchanged." },
        };
        if (m_local)
            p.push_back({ "bandwidth", "Pose bandwidth", ParamSpec::Kind::Double, "0.5", 0.05, 100, {},
                "Width of the pose weighting, in units of the median pose distance of the training frames." });
        p.push_back({ "distance-constraint", "Distance constraints", ParamSpec::Kind::Bool, m_local ? "true" : "false",
            0, 0, {},
            "Keep the marker's distances to the donors that move most rigidly with it near their values at the gap "
            "edges (after Tits et al. 2018's soft skeleton); the more the reconstruction missed the edges, the more "
            "they count. Needs edge correction and measured frames on both sides." });
        p.push_back({ "frame-markers", "Local frame markers", ParamSpec::Kind::Int, "6", 0, 12, {},
            "Express the markers in a frame fitted, frame by frame, to this many of the donors that move most "
            "rigidly with the marker (seen throughout the gap); 0 = world axes, only the centroid removed." });
        p.push_back({ "partners", "Distance partners", ParamSpec::Kind::Int, "6", 1, 12, {},
            "How many of the most rigid donors (distance SD under 20 mm) the distance constraints use." });
        return p;
    }
    FillRequirements requirements(const ParamValues&, std::int64_t) const override { return { 0, 0, 3 }; }

    Result<FillOutcome> fill(const FillRequest& req) const override
    {
        if (auto st = checkRequest(req); !st)
            return st.error();
        PcaOptions o;
        const Trial& trial = *req.trial;
        const double scaleMm = unitScale(trial.units);
        o.sigma = req.params.number("weight-scale", 200.0) * scaleMm;
        o.targetWeight = req.params.number("target-weight", 0.02);
        o.distal = req.params.number("distal-threshold", 0.5);
        o.minCum = req.params.number("min-cum-sv", 0.99);
        o.edgeCorrection = req.params.flag("edge-correction", true);
        const std::string variant = req.params.text("variant", "least-squares");
        o.window = req.params.integer("window", 1500);
        o.maxTrain = req.params.integer("max-train", 300);
        o.local = m_local;
        o.distanceConstraint = req.params.flag("distance-constraint", m_local);
        o.partners = static_cast<int>(req.params.integer("partners", 6));
        o.frameMarkers = static_cast<int>(req.params.integer("frame-markers", 6));
        o.unitsPerMm = scaleMm;
        o.bandwidth = req.params.number("bandwidth", 0.5);
        o.minWeight = req.params.number("min-weight", m_local ? 1e-2 : 1e-4);
        if (!(o.sigma > 0) || !(o.targetWeight > 0) || !(o.distal >= 0) || !(o.minCum > 0 && o.minCum <= 1)
            || o.window < 0 || o.maxTrain < 0 || !(o.bandwidth > 0) || o.partners < 1 || o.partners > 12
            || o.frameMarkers < 0 || o.frameMarkers > 12)
            return makeError(ErrorCode::InvalidArgument,
                "weight-scale, target-weight and bandwidth must be > 0, "
                "min-cum-sv in (0, 1], window and max-train >= 0, partners 1-12, frame-markers 0-12");
        if (variant != "reference" && variant != "least-squares")
            return makeError(ErrorCode::InvalidArgument, "variant must be reference or least-squares");
        o.leastSquares = variant == "least-squares";
        return run(req, o);
    }

private:
    Result<FillOutcome> run(const FillRequest& req, const PcaOptions& o) const;
    bool m_local;
};

Result<FillOutcome> PcaFill::run(const FillRequest& req, const PcaOptions& o) const
{
    const Trial& trial = *req.trial;
    const Trajectory& target = trial.markers[req.marker].traj;
    const auto frames = static_cast<std::int64_t>(target.frameCount());
    const std::int64_t wBegin = o.window > 0 ? std::max<std::int64_t>(0, req.gap.begin - o.window) : 0;
    const std::int64_t wEnd = o.window > 0 ? std::min(frames, req.gap.end + o.window) : frames;

    // Frames of the window where the target is seen (outside the gap, by definition of a gap).
    countFrames(wEnd - wBegin);
    std::vector<std::int64_t> targetFrames;
    for (std::int64_t f = wBegin; f < wEnd; ++f)
        if (target.isValid(f) && !req.gap.contains(f))
            targetFrames.push_back(f);
    // Up to 200 of them, evenly strided, for the donor distances (a mean distance needs no more).
    std::vector<std::int64_t> distFrames;
    {
        const std::size_t step = std::max<std::size_t>(1, targetFrames.size() / 200);
        for (std::size_t i = 0; i < targetFrames.size(); i += step)
            distFrames.push_back(targetFrames[i]);
    }

    // 1. Donors seen in at least one gap frame.
    struct Donor
    {
        std::size_t m;
        double dist;
        bool gapped; // missing somewhere in the gap
        double sd; // spread of the distance to the target
    };
    std::vector<Donor> donors;
    for (const std::size_t m : nearestDonors(trial, req.marker, req.gap)) {
        const Trajectory& d = trial.markers[m].traj;
        std::int64_t seen = 0;
        for (std::int64_t f = req.gap.begin; f < req.gap.end; ++f)
            seen += d.isValid(f) ? 1 : 0;
        if (seen == 0)
            continue;
        const auto s = memoDistanceStats(target, d, distFrames);
        if (s.count < 3)
            continue;
        donors.push_back({ m, s.mean, seen < req.gap.size(), s.sd });
    }
    double meanDist = 0.0;
    for (const auto& d : donors)
        meanDist += d.dist;
    if (!donors.empty())
        meanDist /= static_cast<double>(donors.size());
    std::vector<Donor> faint; // left out for their small weight; taken back if too few are seen
    {
        std::vector<Donor> kept;
        for (const auto& d : donors) {
            if (d.gapped && d.dist > o.distal * meanDist)
                continue;
            if (std::exp(-d.dist * d.dist / (2.0 * o.sigma * o.sigma)) < o.minWeight)
                faint.push_back(d);
            else
                kept.push_back(d);
        }
        donors = std::move(kept);
        std::sort(faint.begin(), faint.end(), [](const Donor& a, const Donor& b) { return a.dist < b.dist; });
    }
    // Every gap frame needs 3 donors seen: take back the nearest faint donors while one has fewer.
    auto fewestSeen = [&] {
        int least = std::numeric_limits<int>::max();
        for (std::int64_t f = req.gap.begin; f < req.gap.end; ++f) {
            int seen = 0;
            for (const auto& d : donors)
                seen += trial.markers[d.m].traj.isValid(f) ? 1 : 0;
            least = std::min(least, seen);
        }
        return least;
    };
    for (std::size_t k = 0; k < faint.size() && fewestSeen() < 3; ++k)
        donors.push_back(faint[k]);

    // 2. Training frames; drop the donor missing most often until there are enough. With many
    //    more usable frames than max-train, an even stride of them is checked (3x max-train).
    std::vector<std::int64_t> train;
    auto allSeen = [&](std::int64_t f) {
        for (const auto& d : donors)
            if (!trial.markers[d.m].traj.isValid(f))
                return false;
        return true;
    };
    const std::size_t scanStep =
        o.maxTrain > 0 ? std::max<std::size_t>(1, targetFrames.size() / (3 * static_cast<std::size_t>(o.maxTrain))) : 1;
    auto collectTraining = [&] {
        train.clear();
        for (std::size_t i = 0; i < targetFrames.size(); i += scanStep)
            if (allSeen(targetFrames[i]))
                train.push_back(targetFrames[i]);
    };
    collectTraining();
    auto minTrain = [&] { return std::max<std::size_t>(20, donors.size() + 2); };
    while (train.size() < minTrain() && donors.size() > 3) {
        std::size_t worst = 0, worstMissing = 0;
        for (std::size_t k = 0; k < donors.size(); ++k) {
            std::size_t missing = 0;
            for (const std::int64_t f : targetFrames)
                missing += trial.markers[donors[k].m].traj.isValid(f) ? 0 : 1;
            if (missing > worstMissing) {
                worstMissing = missing;
                worst = k;
            }
        }
        if (worstMissing == 0)
            break;
        donors.erase(donors.begin() + static_cast<std::ptrdiff_t>(worst));
        collectTraining();
    }
    const std::string where = framesText(trial, req.gap.begin, req.gap.end);
    if (donors.size() < 3)
        return makeError(ErrorCode::NotEnoughDonors,
            "needs 3 other markers seen in " + where + "; found " + std::to_string(donors.size()));
    if (train.size() < minTrain())
        return makeError(ErrorCode::NotEnoughContext,
            "needs " + std::to_string(minTrain()) + " frames near the gap where the marker and its "
                + std::to_string(donors.size()) + " donors are all seen; there are " + std::to_string(train.size()));
    // Every gap frame needs 3 donors seen.
    for (std::int64_t f = req.gap.begin; f < req.gap.end; ++f) {
        int seen = 0;
        for (const auto& d : donors)
            seen += trial.markers[d.m].traj.isValid(f) ? 1 : 0;
        if (seen < 3)
            return makeError(ErrorCode::NotEnoughDonors,
                "only " + std::to_string(seen) + " donor markers are seen at " + framesText(trial, f, f + 1)
                    + "; needs 3");
    }
    // Edge frames for the continuity correction: the nearest usable frames either side (before thinning).
    std::int64_t edgeBefore = -1, edgeAfter = -1;
    if (o.edgeCorrection) {
        const auto it = std::lower_bound(targetFrames.begin(), targetFrames.end(), req.gap.begin);
        for (auto b = it; b != targetFrames.begin();)
            if (allSeen(*--b)) {
                edgeBefore = *b;
                break;
            }
        for (auto a = it; a != targetFrames.end(); ++a)
            if (allSeen(*a)) {
                edgeAfter = *a;
                break;
            }
    }
    if (o.maxTrain > 0 && train.size() > static_cast<std::size_t>(o.maxTrain)) {
        std::vector<std::int64_t> thin;
        const double step = static_cast<double>(train.size()) / static_cast<double>(o.maxTrain);
        for (std::int64_t i = 0; i < o.maxTrain; ++i)
            thin.push_back(train[static_cast<std::size_t>(static_cast<double>(i) * step)]);
        train = std::move(thin);
    }

    // 3. Anchors: donors seen in every gap frame. `rigid`: the same, in order of how little their
    //    distance to the target varies; the frame markers (step 3) and the distance partners
    //    (step 7) are taken from its front.
    const std::size_t nd = donors.size();
    std::vector<std::size_t> anchors;
    for (std::size_t k = 0; k < nd; ++k)
        if (!donors[k].gapped)
            anchors.push_back(k);
    std::vector<std::size_t> rigid = anchors;
    std::sort(rigid.begin(), rigid.end(), [&](std::size_t a, std::size_t b) {
        return donors[a].sd != donors[b].sd ? donors[a].sd < donors[b].sd : a < b;
    });

    // Rows: training frames, gap frames, then the edge frames (t0, t1) if any. Column block 0 is
    // the target, block k+1 donor k. `seen(r, k)` tells whether block k holds a measured sample.
    const auto nTrain = static_cast<Eigen::Index>(train.size());
    const auto nGap = static_cast<Eigen::Index>(req.gap.size());
    const Eigen::Index nEdge = (edgeBefore >= 0 ? 1 : 0) + (edgeAfter >= 0 ? 1 : 0);
    const auto cols = static_cast<Eigen::Index>(3 * (nd + 1));
    auto frameOf = [&](Eigen::Index r) {
        if (r < nTrain)
            return train[static_cast<std::size_t>(r)];
        if (r < nTrain + nGap)
            return req.gap.begin + (r - nTrain);
        return (r == nTrain + nGap && edgeBefore >= 0) ? edgeBefore : edgeAfter;
    };
    thread_local Eigen::MatrixXd x;
    x.resize(nTrain + nGap + nEdge, cols);
    Eigen::MatrixXd centre(x.rows(), 3);
    // The frame markers (step 3): the anchors whose distance to the target varies least.
    std::vector<std::size_t> frameSet(rigid.begin(),
        rigid.begin() + static_cast<std::ptrdiff_t>(std::min(rigid.size(), std::size_t(o.frameMarkers))));
    auto framePoints = [&](std::int64_t f) {
        FramePoints q(3, static_cast<Eigen::Index>(frameSet.size()));
        for (std::size_t i = 0; i < frameSet.size(); ++i) {
            const Vec3 p = at(trial.markers[donors[frameSet[i]].m].traj, f);
            q.col(static_cast<Eigen::Index>(i)) = Eigen::Vector3d(p[0], p[1], p[2]);
        }
        return q;
    };
    FramePoints reference;
    bool localFrame = frameSet.size() >= 3;
    if (localFrame) {
        // Reference pose: the frame markers at the first training frame, centred. It depends on the
        // training frames only, so the test gaps of `auto` (same training frames) share one
        // decomposition.
        reference = framePoints(train.front());
        reference.colwise() -= reference.rowwise().mean();
        // Nearly collinear frame markers leave the rotation about their line undetermined.
        const Eigen::Vector3d spread = Eigen::JacobiSVD<FramePoints>(reference).singularValues();
        localFrame = spread(1) > 0.05 * spread(0);
    }
    if (!localFrame)
        frameSet.clear();
    // The rotations of the gap and edge rows, for the way back to world coordinates.
    std::vector<Eigen::Matrix3d> rotation(localFrame ? static_cast<std::size_t>(nGap + nEdge) : 0);
    // Rotations and centroids per frame, shared by the fills of one thread that use the same frame
    // markers and reference (auto's test gaps and variants: the same training frames).
    RotationCache& rotations = rotationCache();
    if (localFrame) {
        std::vector<std::size_t> ids;
        for (const std::size_t k : frameSet)
            ids.push_back(donors[k].m);
        rotations.use(ids, reference);
    }
    for (Eigen::Index r = 0; r < x.rows(); ++r) {
        const std::int64_t f = frameOf(r);
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
        if (localFrame) {
            const RotationCache::Pose& pose = rotations.pose(f, framePoints(f));
            c = pose.centroid;
            R = pose.rotation;
            if (r >= nTrain)
                rotation[static_cast<std::size_t>(r - nTrain)] = R;
        } else {
            for (const std::size_t k : anchors) {
                const Vec3 p = at(trial.markers[donors[k].m].traj, f);
                c += Eigen::Vector3d(p[0], p[1], p[2]);
            }
            if (!anchors.empty())
                c /= static_cast<double>(anchors.size());
        }
        centre.row(r) = c.transpose();
        const bool gapRow = r >= nTrain && r < nTrain + nGap;
        for (std::size_t k = 0; k <= nd; ++k) {
            const Trajectory& t = k == 0 ? target : trial.markers[donors[k - 1].m].traj;
            const auto col = static_cast<Eigen::Index>(3 * k);
            if ((k == 0 && gapRow) || !t.isValid(f)) {
                x.row(r).segment<3>(col).setZero(); // zeroed in the normalised space below
                continue;
            }
            const Vec3 p = at(t, f);
            const Eigen::Vector3d v(p[0] - c.x(), p[1] - c.y(), p[2] - c.z());
            if (localFrame)
                x.row(r).segment<3>(col) = (R * v).transpose();
            else
                x.row(r).segment<3>(col) = v.transpose();
        }
    }

    // 4. Normalise and weight.
    const auto trainRows = x.topRows(nTrain);
    const Eigen::RowVectorXd mu = trainRows.colwise().mean();
    Eigen::RowVectorXd sd = ((trainRows.rowwise() - mu).array().square().colwise().sum()
        / static_cast<double>(std::max<Eigen::Index>(1, nTrain)))
                                .sqrt();
    for (Eigen::Index c = 0; c < sd.size(); ++c)
        if (!(sd(c) > 1e-12))
            sd(c) = 1.0;
    Eigen::RowVectorXd w(cols);
    w.head<3>().setConstant(o.targetWeight);
    for (std::size_t k = 0; k < nd; ++k)
        w.segment<3>(static_cast<Eigen::Index>(3 * (k + 1)))
            .setConstant(std::exp(-donors[k].dist * donors[k].dist / (2.0 * o.sigma * o.sigma)));
    thread_local Eigen::MatrixXd nn;
    // Column by column with scalar operands, so the loop is vectorised; each value is the same
    // ((x - mu) / sd) * w, rounded the same way.
    nn.resize(x.rows(), cols);
    for (Eigen::Index c = 0; c < cols; ++c)
        nn.col(c) = ((x.col(c).array() - mu(c)) / sd(c)) * w(c);
    // Missing entries of the gap and edge rows: 0 in the normalised space.
    std::vector<std::vector<Eigen::Index>> patternCols; // zeroed columns per distinct pattern
    std::map<std::vector<bool>, int> patternIndex;
    std::vector<int> rowPattern(static_cast<std::size_t>(nGap + nEdge));
    for (Eigen::Index r = nTrain; r < x.rows(); ++r) {
        const std::int64_t f = frameOf(r);
        std::vector<bool> missing(nd + 1, false);
        missing[0] = true; // the target is reconstructed in every gap and edge row
        for (std::size_t k = 0; k < nd; ++k)
            missing[k + 1] = !trial.markers[donors[k].m].traj.isValid(f);
        for (std::size_t k = 0; k <= nd; ++k)
            if (missing[k])
                nn.row(r).segment<3>(static_cast<Eigen::Index>(3 * k)).setZero();
        auto [it, inserted] = patternIndex.emplace(missing, static_cast<int>(patternCols.size()));
        if (inserted) {
            std::vector<Eigen::Index> zc;
            for (std::size_t k = 0; k <= nd; ++k)
                if (missing[k])
                    for (int d = 0; d < 3; ++d)
                        zc.push_back(static_cast<Eigen::Index>(3 * k + static_cast<std::size_t>(d)));
            patternCols.push_back(std::move(zc));
        }
        rowPattern[static_cast<std::size_t>(r - nTrain)] = it->second;
    }

    // Training covariance (population), frame-weighted for local-pca.
    const auto nnTrain = nn.topRows(nTrain);
    const int kind = o.local ? 2 : 1;
    Eigen::VectorXd fw;
    if (o.local) {
        // Pose distance of each training frame to the edge poses: mean donor distance (centred).
        std::vector<Eigen::Index> refRows;
        for (Eigen::Index r = nTrain + nGap; r < x.rows(); ++r)
            refRows.push_back(r);
        if (refRows.empty())
            refRows.push_back(nTrain); // no edge: the first gap frame (its seen donors)
        // Column by column over all training rows at once (contiguous, vectorised); per row the
        // same sums in the same order as a row-by-row loop.
        Eigen::ArrayXd dist = Eigen::ArrayXd::Constant(nTrain, std::numeric_limits<double>::infinity());
        Eigen::ArrayXd sum(nTrain);
        for (const Eigen::Index e : refRows) {
            const std::int64_t fe = frameOf(e);
            sum.setZero();
            int count = 0;
            for (std::size_t k = 0; k < nd; ++k) {
                if (!trial.markers[donors[k].m].traj.isValid(fe))
                    continue;
                const auto c = static_cast<Eigen::Index>(3 * (k + 1));
                sum += ((x.col(c).head(nTrain).array() - x(e, c)).square()
                    + (x.col(c + 1).head(nTrain).array() - x(e, c + 1)).square()
                    + (x.col(c + 2).head(nTrain).array() - x(e, c + 2)).square())
                           .sqrt();
                ++count;
            }
            if (count)
                dist = dist.min(sum / static_cast<double>(count));
        }
        std::vector<double> sorted(dist.data(), dist.data() + dist.size());
        std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
        const double h = std::max(1e-9, sorted[sorted.size() / 2] * o.bandwidth);
        fw = (-(dist / h).square() / 2.0).exp();
        fw /= fw.sum();
    }
    // The decomposition: from the cache when these exact training rows (and frame weights) were
    // decomposed before on this thread, else computed (the covariance too) and kept.
    const AxesCache::Entry* entry = axesCache().find(kind, nnTrain, o.local ? &fw : nullptr, {});
    if (!entry) {
        AxesCache::Entry e;
        e.kind = kind;
        e.train = nnTrain;
        e.frameWeights = fw;
        if (o.local) {
            e.cov.noalias() = nnTrain.transpose() * fw.asDiagonal() * nnTrain;
        } else {
            e.cov.setZero(cols, cols);
            e.cov.selfadjointView<Eigen::Lower>().rankUpdate(nnTrain.transpose(), 1.0 / static_cast<double>(nTrain));
            e.cov.triangularView<Eigen::StrictlyUpper>() = e.cov.transpose();
        }
        e.axes = decompose(e.cov);
        entry = &axesCache().put(std::move(e));
    }
    // Copies: the cache may move on below.
    const Eigen::MatrixXd vN = entry->axes.vectors;
    const int kN = componentsNeeded(entry->axes.values, o.minCum);
    Eigen::MatrixXd cov;
    if (!o.leastSquares)
        cov = entry->cov;

    // 5. Reconstruct the target's columns, one frame group at a time.
    Eigen::MatrixXd rec(nGap + nEdge, 3);
    int kUsed = kN;
    for (std::size_t p = 0; p < patternCols.size(); ++p) {
        std::vector<Eigen::Index> rows;
        for (Eigen::Index r = 0; r < nGap + nEdge; ++r)
            if (rowPattern[static_cast<std::size_t>(r)] == static_cast<int>(p))
                rows.push_back(nTrain + r);
        const auto& zc = patternCols[p];
        Eigen::MatrixXd m0(static_cast<Eigen::Index>(rows.size()), cols);
        for (std::size_t i = 0; i < rows.size(); ++i)
            m0.row(static_cast<Eigen::Index>(i)) = nn.row(rows[i]);
        Eigen::MatrixXd target3;
        if (o.leastSquares) {
            std::vector<bool> zero(static_cast<std::size_t>(cols), false);
            for (const auto c : zc)
                zero[static_cast<std::size_t>(c)] = true;
            std::vector<Eigen::Index> obs;
            for (Eigen::Index c = 0; c < cols; ++c)
                if (!zero[static_cast<std::size_t>(c)])
                    obs.push_back(c);
            const Eigen::Index k = std::min<Eigen::Index>(kN, static_cast<Eigen::Index>(obs.size()));
            Eigen::MatrixXd vObs(static_cast<Eigen::Index>(obs.size()), k),
                mObs(m0.rows(), static_cast<Eigen::Index>(obs.size()));
            for (std::size_t i = 0; i < obs.size(); ++i) {
                vObs.row(static_cast<Eigen::Index>(i)) = vN.row(obs[i]).head(k);
                mObs.col(static_cast<Eigen::Index>(i)) = m0.col(obs[i]);
            }
            // Scores by least squares in the weighted space, ridge-free: V_obs has orthonormal-ish columns.
            const Eigen::MatrixXd scores = vObs.colPivHouseholderQr().solve(mObs.transpose()).transpose();
            target3 = scores * vN.topRows<3>().leftCols(k).transpose();
        } else {
            Eigen::MatrixXd cov0 = cov;
            for (const auto c : zc) {
                cov0.row(c).setZero();
                cov0.col(c).setZero();
            }
            const AxesCache::Entry* e0 = axesCache().find(kind, nnTrain, o.local ? &fw : nullptr, zc);
            if (!e0) {
                AxesCache::Entry e;
                e.kind = kind;
                e.train = nnTrain;
                e.frameWeights = fw;
                e.zeroed = zc;
                e.axes = decompose(cov0);
                e0 = &axesCache().put(std::move(e));
            }
            const Axes& axes0 = e0->axes;
            const Eigen::Index k = std::max(kN, componentsNeeded(axes0.values, o.minCum));
            kUsed = std::max<int>(kUsed, static_cast<int>(k));
            const Eigen::MatrixXd v0 = axes0.vectors.leftCols(k);
            const Eigen::MatrixXd t = v0.transpose() * vN.leftCols(k);
            target3 = (m0 * v0) * (t * vN.topRows<3>().leftCols(k).transpose());
        }
        for (std::size_t i = 0; i < rows.size(); ++i)
            rec.row(rows[i] - nTrain) = target3.row(static_cast<Eigen::Index>(i));
    }

    const auto len = static_cast<std::size_t>(nGap);
    // Back to world coordinates: un-weight, un-normalise, rotate back, add the centroid.
    auto position = [&](Eigen::Index r, int d) {
        if (!localFrame)
            return rec(r, d) / w(d) * sd(d) + mu(d) + centre(nTrain + r, d);
        Eigen::Vector3d l;
        for (int e = 0; e < 3; ++e)
            l(e) = rec(r, e) / w(e) * sd(e) + mu(e);
        return rotation[static_cast<std::size_t>(r)].col(d).dot(l) + centre(nTrain + r, d);
    };
    std::vector<double> out[3];
    for (int d = 0; d < 3; ++d) {
        out[d].resize(len);
        for (Eigen::Index r = 0; r < nGap; ++r)
            out[d][static_cast<std::size_t>(r)] = position(r, d);
    }
    // 6. Continuity correction: offset(t) = (1 - s) o0 + s o1, s = (t - t0) / (t1 - t0).
    double o0[3] = { 0, 0, 0 }, o1[3] = { 0, 0, 0 };
    if (nEdge > 0) {
        Eigen::Index r = nGap;
        if (edgeBefore >= 0) {
            const Vec3 p = at(target, edgeBefore);
            for (int d = 0; d < 3; ++d)
                o0[d] = p[static_cast<std::size_t>(d)] - position(r, d);
            ++r;
        }
        if (edgeAfter >= 0) {
            const Vec3 p = at(target, edgeAfter);
            for (int d = 0; d < 3; ++d)
                o1[d] = p[static_cast<std::size_t>(d)] - position(r, d);
        }
        if (edgeBefore < 0)
            std::copy(o1, o1 + 3, o0);
        if (edgeAfter < 0)
            std::copy(o0, o0 + 3, o1);
        for (std::size_t i = 0; i < len; ++i) {
            const std::int64_t f = req.gap.begin + static_cast<std::int64_t>(i);
            const double s = (edgeBefore >= 0 && edgeAfter >= 0)
                ? static_cast<double>(f - edgeBefore) / static_cast<double>(edgeAfter - edgeBefore)
                : 0.0;
            for (int d = 0; d < 3; ++d)
                out[d][i] += (1.0 - s) * o0[d] + s * o1[d];
        }
    }
    // 7. Distance constraints, between two measured edges.
    std::size_t constrained = 0;
    if (o.distanceConstraint && edgeBefore >= 0 && edgeAfter >= 0) {
        std::vector<Partner> partners;
        for (const std::size_t k : rigid) {
            if (!(donors[k].sd < 20.0 * o.unitsPerMm) || partners.size() == static_cast<std::size_t>(o.partners))
                break;
            const Trajectory& d = trial.markers[donors[k].m].traj;
            partners.push_back({ &d, distance(at(target, edgeBefore), at(d, edgeBefore)),
                distance(at(target, edgeAfter), at(d, edgeAfter)), std::max(donors[k].sd, 0.2 * o.unitsPerMm) });
        }
        const double misfit = std::sqrt(
            (o0[0] * o0[0] + o0[1] * o0[1] + o0[2] * o0[2] + o1[0] * o1[0] + o1[1] * o1[1] + o1[2] * o1[2]) / 2.0);
        constrainDistances(out, partners, req.gap.begin, edgeBefore, edgeAfter, misfit, o.unitsPerMm);
        constrained = partners.size();
    }
    if (!allFinite(out[0]) || !allFinite(out[1]) || !allFinite(out[2]))
        return makeError(ErrorCode::Refused, "the reconstruction is not finite");
    std::vector<std::int64_t> context;
    if (o.edgeCorrection) {
        if (edgeBefore >= 0)
            context.push_back(edgeBefore);
        if (edgeAfter >= 0)
            context.push_back(edgeAfter);
    } else {
        if (req.gap.begin > 0 && target.isValid(req.gap.begin - 1))
            context.push_back(req.gap.begin - 1);
        if (req.gap.end < frames && target.isValid(req.gap.end))
            context.push_back(req.gap.end);
    }
    FillOutcome out3 = makeOutcome(req, std::move(out[0]), std::move(out[1]), std::move(out[2]), context, id());
    for (const auto& d : donors)
        out3.donors.push_back(d.m);
    std::size_t coMissing = 0;
    for (const auto& d : donors)
        coMissing += d.gapped ? 1 : 0;
    out3.note = std::to_string(nd) + " markers";
    if (coMissing)
        out3.note += " (" + std::to_string(coMissing) + " also missing in the gap, reconstructed with it)";
    out3.note += ", " + std::to_string(kUsed) + " components, " + std::to_string(train.size()) + " training frames"
        + (localFrame ? ", local frame of " + std::to_string(frameSet.size()) + " markers" : "")
        + (nEdge > 0 ? ", edge-corrected" : "")
        + (constrained == 1   ? ", distance to 1 marker kept"
                : constrained ? ", distances to " + std::to_string(constrained) + " markers kept"
                              : "");
    return out3;
}

} // namespace

std::unique_ptr<FillMethod> makePcaFill()
{
    return std::make_unique<PcaFill>(false);
}

std::unique_ptr<FillMethod> makeLocalPcaFill()
{
    return std::make_unique<PcaFill>(true);
}

} // namespace trajfill
