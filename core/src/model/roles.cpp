// SPDX-License-Identifier: GPL-3.0-or-later
#include <trajfill/model/roles.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <functional>
#include <string_view>
#include <unordered_map>

namespace trajfill {

const char* toString(PointRole role)
{
    switch (role) {
    case PointRole::Marker: return "marker";
    case PointRole::ModelOutput: return "model-output";
    case PointRole::Virtual: return "virtual";
    case PointRole::Unlabeled: return "unlabeled";
    case PointRole::Constant: return "constant";
    case PointRole::Duplicate: return "duplicate";
    }
    return "marker";
}

std::optional<PointRole> pointRoleFromString(std::string_view text)
{
    for (const PointRole r : { PointRole::Marker, PointRole::ModelOutput, PointRole::Virtual, PointRole::Unlabeled,
             PointRole::Constant, PointRole::Duplicate })
        if (text == toString(r))
            return r;
    return std::nullopt;
}

namespace {

bool contains(std::string_view s, std::string_view part)
{
    return s.find(part) != std::string_view::npos;
}
bool startsWith(std::string_view s, std::string_view p)
{
    return s.substr(0, p.size()) == p;
}
bool endsWith(std::string_view s, std::string_view p)
{
    return s.size() >= p.size() && s.substr(s.size() - p.size()) == p;
}
bool isUpper(char c)
{
    return c >= 'A' && c <= 'Z';
}
bool isDigit(char c)
{
    return c >= '0' && c <= '9';
}

/// Plug-in Gait bone points: segment code + O(rigin)/A(nterior)/L(ateral)/P(roximal), "LFEO".
bool pigBone(std::string_view l)
{
    static constexpr std::array<std::string_view, 19> segments { "PEL", "LFE", "RFE", "LTI", "RTI", "LFO", "RFO", "LTO",
        "RTO", "HED", "TRX", "LCL", "RCL", "LHU", "RHU", "LRA", "RRA", "LHN", "RHN" };
    if (l.size() != 4)
        return false;
    const char c = l[3];
    return (c == 'O' || c == 'A' || c == 'L' || c == 'P')
        && std::find(segments.begin(), segments.end(), l.substr(0, 3)) != segments.end();
}

/// Joint centres: "LHJC", "R_HJC", "LCalJC", "RHJC2", "LKJC_CGM_2.4".
bool jointCentre(std::string_view l)
{
    std::size_t e = l.size();
    while (e > 0 && isDigit(l[e - 1]))
        --e;
    return endsWith(l.substr(0, e), "JC") || contains(l, "JC_");
}

/// The labels of the trial (bare), for rules that look at a point's siblings.
using LabelSet = std::set<std::string, std::less<>>;

bool cmuBoneName(std::string_view l)
{
    return l.size() == 4 && isUpper(l[0]) && isUpper(l[1]) && isUpper(l[2]) && l[3] == '0';
}

/// CMU's skeleton points ("PEL0", "LFE0"): only with at least three of them in the trial.
bool cmuBone(std::string_view l, const std::set<std::string, std::less<>>* labels)
{
    if (!cmuBoneName(l))
        return false;
    if (!labels)
        return true;
    int n = 0;
    for (const auto& o : *labels)
        n += cmuBoneName(o) ? 1 : 0;
    return n >= 3;
}

struct Rule
{
    RoleNameRule info;
    std::function<bool(std::string_view, const LabelSet*)> matches;
};

/// A Plug-in Gait bone point only counts when its segment's origin and a second axis point are in
/// the trial too ("LFEO" with "LFEA"): a lone "LCLA" or "RFOO" is a physical marker of another set.
bool pigBoneWithSiblings(std::string_view l, const LabelSet* labels)
{
    if (!pigBone(l))
        return false;
    if (!labels)
        return true;
    const std::string seg(l.substr(0, 3));
    int found = 0;
    for (const char c : { 'O', 'A', 'L', 'P' })
        found += labels->count(seg + c) ? 1 : 0;
    return labels->count(seg + 'O') && found >= 2;
}

const std::vector<Rule>& rules()
{
    static const std::vector<Rule> table {
        { { "unlabeled", PointRole::Unlabeled,
              "unlabelled trajectory: '*' followed by a number (\"*12\"), or Unlabel#N, the name TrajFill's text "
              "readers give a column without a name" },
            [](std::string_view l, const LabelSet*) {
                constexpr std::string_view unnamed = "Unlabel#";
                if (l.size() > unnamed.size() && l.substr(0, unnamed.size()) == unnamed)
                    return std::all_of(l.begin() + static_cast<std::ptrdiff_t>(unnamed.size()), l.end(),
                        [](char c) { return c >= '0' && c <= '9'; });
                return l.size() > 1 && l[0] == '*';
            } },
        { { "vicon-model-output", PointRole::ModelOutput,
              "Vicon model outputs: names containing Angle, Force, Moment, Power, GRF or Reaction (\"LKneeAngles\")" },
            [](std::string_view l, const LabelSet*) {
                for (const char* p : { "Angle", "Power", "Force", "Moment", "GRF", "Reaction" })
                    if (contains(l, p))
                        return true;
                return false;
            } },
        { { "centre-of-mass", PointRole::Virtual,
              "centre of mass: CentreOfMass, CenterOfMass, CoM, COM (\"CentreOfMassFloor\")" },
            [](std::string_view l, const LabelSet*) {
                return contains(l, "CentreOfMass") || contains(l, "CenterOfMass") || l == "CoM" || l == "COM"
                    || startsWith(l, "CoM_") || startsWith(l, "COM_");
            } },
        { { "pig-bone", PointRole::Virtual,
              "Plug-in Gait bone points: segment code + O/A/L/P, with the segment's O and another of its points "
              "present (\"LFEO\", \"PELA\")" },
            [](std::string_view l, const LabelSet* labels) { return pigBoneWithSiblings(l, labels); } },
        { { "cmu-bone", PointRole::Virtual,
              "CMU skeleton points: three capitals and a zero (\"PEL0\", \"LHJ0\", \"LFE0\"), with two more such "
              "points in the trial" },
            [](std::string_view l, const LabelSet* labels) { return cmuBone(l, labels); } },
        { { "cgm2", PointRole::Virtual,
              "pyCGM2 computed points: names containing _CGM (\"LFEMUR_CGM_2.4O\", \"LHJC_CGM_2.4\")" },
            [](std::string_view l, const LabelSet*) { return contains(l, "_CGM"); } },
        { { "joint-centre", PointRole::Virtual,
              "joint centres: ending in JC, JC plus a number, or containing JC_ (\"LHJC\", \"R_HJC\", \"RHJC2\")" },
            [](std::string_view l, const LabelSet*) { return jointCentre(l); } },
        { { "joint", PointRole::Virtual, "OpenSim joint points: names containing Joint (\"RKneeJoint\")" },
            [](std::string_view l, const LabelSet*) { return contains(l, "Joint"); } },
        { { "centre", PointRole::Virtual,
              "computed centres: names containing Center, Centre or ending in Cen (\"LeftHipCenter\", \"LMidCen\")" },
            [](std::string_view l, const LabelSet*) {
                return contains(l, "Center") || contains(l, "Centre") || endsWith(l, "Cen");
            } },
        { { "mid", PointRole::Virtual,
              "midpoints: Mid followed by a capital or '_' (\"MidASIS\", \"Mid_HJC\"), not \"R.Midfoot\"" },
            [](std::string_view l, const LabelSet*) {
                return l.size() > 3 && startsWith(l, "Mid") && (isUpper(l[3]) || l[3] == '_');
            } },
        { { "ground", PointRole::Virtual,
              "ground projections: ending in Ground or containing _Ground (\"RHeelGround\")" },
            [](std::string_view l, const LabelSet*) { return endsWith(l, "Ground") || contains(l, "_Ground"); } },
        { { "origin", PointRole::Virtual, "segment origins: names containing Origin (\"pHipOrigin\")" },
            [](std::string_view l, const LabelSet*) { return contains(l, "Origin"); } },
    };
    return table;
}

std::string trimmed(std::string s)
{
    while (!s.empty() && (s.back() == ' ' || s.back() == '\0'))
        s.pop_back();
    std::size_t b = 0;
    while (b < s.size() && s[b] == ' ')
        ++b;
    return s.substr(b);
}

/// True when every measured sample is bit-identical to the first (and there are at least two).
bool neverMoves(const Trajectory& t)
{
    std::size_t first = t.valid.size(), count = 0;
    for (std::size_t f = 0; f < t.valid.size(); ++f) {
        if (!t.valid[f])
            continue;
        if (first == t.valid.size()) {
            first = f;
        } else if (t.x[f] != t.x[first] || t.y[f] != t.y[first] || t.z[f] != t.z[first]) {
            return false;
        }
        ++count;
    }
    return count >= 2;
}

std::uint64_t mix(std::uint64_t h, std::uint64_t v)
{
    h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    return h;
}

std::uint64_t bitsOf(double d)
{
    std::uint64_t u = 0;
    std::memcpy(&u, &d, sizeof u);
    return u;
}

/// Hash of the validity and the measured samples (missing samples' coordinates do not count).
std::uint64_t sampleHash(const Trajectory& t)
{
    std::uint64_t h = t.valid.size();
    for (std::size_t f = 0; f < t.valid.size(); ++f) {
        if (!t.valid[f]) {
            h = mix(h, 0x5bd1e995ULL + f);
            continue;
        }
        h = mix(h, bitsOf(t.x[f]));
        h = mix(h, bitsOf(t.y[f]));
        h = mix(h, bitsOf(t.z[f]));
    }
    return h;
}

bool sameSamples(const Trajectory& a, const Trajectory& b)
{
    if (a.valid != b.valid)
        return false;
    for (std::size_t f = 0; f < a.valid.size(); ++f)
        if (a.valid[f] && (a.x[f] != b.x[f] || a.y[f] != b.y[f] || a.z[f] != b.z[f]))
            return false;
    return true;
}

} // namespace

const std::vector<RoleNameRule>& roleNameRules()
{
    static const std::vector<RoleNameRule> infos = [] {
        std::vector<RoleNameRule> v;
        for (const auto& r : rules())
            v.push_back(r.info);
        return v;
    }();
    return infos;
}

std::string bareLabel(const std::string& label)
{
    const auto colon = label.rfind(':');
    return colon == std::string::npos ? label : label.substr(colon + 1);
}

namespace {
std::optional<RoleNameRule> matchIn(const std::string& label, const LabelSet* labels)
{
    const std::string bare = bareLabel(label);
    for (const auto& r : rules())
        if (r.matches(bare, labels))
            return r.info;
    return std::nullopt;
}
} // namespace

std::optional<RoleNameRule> matchRoleName(const std::string& label)
{
    return matchIn(label, nullptr);
}

std::set<std::string> c3dModelOutputLabels(const Trial& trial)
{
    std::set<std::string> out;
    if (!trial.c3d)
        return out;
    const auto& items = trial.c3d->items;
    std::int8_t pointGroup = 0;
    for (const auto& it : items)
        if (it.isGroup && it.name == "POINT")
            pointGroup = it.groupId;
    if (pointGroup == 0)
        return out;
    static constexpr std::array<std::string_view, 6> names { "ANGLES", "FORCES", "MOMENTS", "POWERS", "SCALARS",
        "REACTIONS" };
    for (const auto& it : items) {
        if (it.isGroup || it.groupId != pointGroup || it.type != -1 || it.dims.empty())
            continue;
        if (std::find(names.begin(), names.end(), it.name) == names.end())
            continue;
        const std::size_t len = it.dims[0];
        if (len == 0)
            continue;
        for (std::size_t off = 0; off + len <= it.data.size(); off += len)
            out.insert(trimmed(std::string(it.data.begin() + static_cast<std::ptrdiff_t>(off),
                it.data.begin() + static_cast<std::ptrdiff_t>(off + len))));
    }
    return out;
}

void assignPointRoles(Trial& trial)
{
    const auto listed = c3dModelOutputLabels(trial);
    LabelSet labels;
    for (const auto& mk : trial.markers)
        labels.insert(bareLabel(mk.label));
    std::unordered_multimap<std::uint64_t, std::size_t> seen; // sample hash -> earlier point
    for (std::size_t m = 0; m < trial.markers.size(); ++m) {
        Marker& mk = trial.markers[m];
        mk.role = PointRole::Marker;
        if (listed.count(mk.label) || listed.count(bareLabel(mk.label)))
            mk.role = PointRole::ModelOutput;
        else if (const auto rule = matchIn(mk.label, &labels))
            mk.role = rule->role;
        const Trajectory& t = mk.traj;
        if (t.validCount() == 0)
            continue;
        const std::uint64_t h = sampleHash(t);
        const auto range = seen.equal_range(h);
        bool duplicate = false;
        for (auto it = range.first; it != range.second && !duplicate; ++it)
            duplicate = sameSamples(trial.markers[it->second].traj, t);
        seen.emplace(h, m);
        if (mk.role != PointRole::Marker)
            continue;
        if (duplicate)
            mk.role = PointRole::Duplicate;
        else if (neverMoves(t))
            mk.role = PointRole::Constant;
    }
}

bool isDonorCandidate(const Marker& marker)
{
    return marker.donorUse == DonorUse::Always
        || (marker.donorUse == DonorUse::ByRole && marker.role == PointRole::Marker);
}

std::vector<std::size_t> donorCandidates(const Trial& trial)
{
    std::vector<std::size_t> out;
    for (std::size_t m = 0; m < trial.markers.size(); ++m)
        if (isDonorCandidate(trial.markers[m]))
            out.push_back(m);
    return out;
}

std::vector<std::string> setDonorUse(Trial& trial, const std::vector<std::string>& labels, DonorUse use)
{
    std::vector<std::string> unknown;
    for (const auto& l : labels) {
        const int m = trial.findMarkerByName(l);
        if (m < 0)
            unknown.push_back(l);
        else
            trial.markers[static_cast<std::size_t>(m)].donorUse = use;
    }
    return unknown;
}

} // namespace trajfill
