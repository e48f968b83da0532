// SPDX-License-Identifier: GPL-3.0-or-later
// Marker-set definitions (resources/markersets, docs/marker-sets.md) and their matching to real trials.
#include "scene_test_util.h"

#include <trajfill/scene/marker_set.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

using namespace trajfill;
using namespace scene_test;

namespace {

std::string slurp(const std::filesystem::path& p)
{
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

const std::filesystem::path kMarkerSets = kSamples.parent_path() / "markersets";

const MarkerSet& builtin(const std::string& id)
{
    for (const auto& s : builtinMarkerSets())
        if (s.id == id)
            return s;
    ADD_FAILURE() << "no built-in set " << id;
    static const MarkerSet none;
    return none;
}

std::string matchedId(const Trial& t)
{
    const auto m = matchMarkerSet(builtinMarkerSets(), t);
    return m ? m->setId : "(none)";
}

/// The labels of a match's links, "A-B" with the trial's labels.
std::set<std::string> linkLabels(const Trial& t, const std::vector<std::pair<int, int>>& links)
{
    std::set<std::string> out;
    for (const auto& [a, b] : links)
        out.insert(t.markers[static_cast<std::size_t>(a)].label + "-" + t.markers[static_cast<std::size_t>(b)].label);
    return out;
}

Error parseError(const std::string& text)
{
    auto r = parseMarkerSet(text, "my-lab.markerset");
    EXPECT_FALSE(r.ok()) << "parsed:\n" << text;
    return r ? Error {} : r.error();
}

} // namespace

// ---- parsing ----

TEST(MarkerSetParse, ReadsNameMarkersLinksAndHeights)
{
    const auto r = parseMarkerSet("# my lab's set\n"
                                  "name: My lab\n"
                                  "description: three markers\n"
                                  "marker: HEAD HIP   # comment after a line\n"
                                  "marker: TOE\r\n"
                                  "\n"
                                  "top: HEAD\n"
                                  "bottom: TOE\n"
                                  "link: HEAD HIP\n"
                                  "link:\tHIP  TOE\n",
        "/some/folder/my-lab.markerset");
    ASSERT_TRUE(r.ok()) << r.error().describe();
    EXPECT_EQ(r->id, "my-lab");
    EXPECT_EQ(r->name, "My lab");
    EXPECT_EQ(r->description, "three markers");
    EXPECT_EQ(r->markers, (std::vector<std::string> { "HEAD", "HIP", "TOE" }));
    ASSERT_EQ(r->links.size(), 2u);
    EXPECT_EQ(r->links[1], (LabelPair { "HIP", "TOE" }));
    EXPECT_EQ(r->top, std::vector<std::string> { "HEAD" });
    EXPECT_EQ(r->bottom, std::vector<std::string> { "TOE" });
}

TEST(MarkerSetParse, WithoutMarkerLinesTheLinksDeclareTheMarkers)
{
    const auto r = parseMarkerSet("name: sticks only\nlink: A B\nlink: B C\n", "x.markerset");
    ASSERT_TRUE(r.ok()) << r.error().describe();
    EXPECT_EQ(r->markers, (std::vector<std::string> { "A", "B", "C" }));
}

TEST(MarkerSetParse, ErrorsNameTheSourceAndLine)
{
    struct Case
    {
        std::string text;
        std::int64_t line;
        std::string says;
    };
    const std::vector<Case> cases = {
        { "name: x\nmarker: A B\nlink A B\n", 3, "expected 'key: value'" },
        { "name: x\nmarker: A B\n\n# c\nlinks: A B\n", 5, "unknown key 'links'" },
        { "name: x\nmarker: A B C\nlink: A B C\n", 3, "exactly two markers" },
        { "name: x\nmarker: A B\nlink: A\n", 3, "exactly two markers" },
        { "name: x\nmarker: A B\nlink: A A\n", 3, "to itself" },
        { "name: x\nmarker: A B\nlink: A B\nlink: B A\n", 4, "given twice" },
        { "name: x\nmarker: A B\nlink: A LASI\n", 3, "'LASI', which no 'marker:' line declares" },
        { "name: x\nmarker: A B\nmarker: B\n", 3, "declared twice" },
        { "name: x\nmarker: A B\ntop: HEAD\n", 3, "'HEAD'" },
        { "name: x\nname: y\nmarker: A\n", 2, "second 'name:'" },
        { "name:\nmarker: A\n", 1, "needs a value" },
    };
    for (const auto& c : cases) {
        const Error e = parseError(c.text);
        EXPECT_EQ(e.code, ErrorCode::Malformed) << c.text;
        ASSERT_TRUE(e.line.has_value()) << c.text;
        EXPECT_EQ(*e.line, c.line) << c.text;
        EXPECT_NE(e.message.find("my-lab.markerset: line " + std::to_string(c.line) + ": "), std::string::npos)
            << e.message;
        EXPECT_NE(e.message.find(c.says), std::string::npos) << e.message;
    }
    const Error noName = parseError("marker: A B\nlink: A B\n");
    EXPECT_NE(noName.message.find("my-lab.markerset: no 'name:' line"), std::string::npos) << noName.message;
    EXPECT_FALSE(noName.line.has_value());
}

// ---- the built-in sets ----

TEST(BuiltinMarkerSets, EveryShippedFileParsesAndIsCompiledIn)
{
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(kMarkerSets))
        if (e.path().extension() == ".markerset")
            files.push_back(e.path().stem().string());
    std::sort(files.begin(), files.end());
    const std::vector<std::string> expected = { "cgm2", "opensim-hamner-2010", "opensim-rajagopal-2015",
        "optitrack-lower-limb", "plug-in-gait-full-body", "plug-in-gait-lower-body" };
    EXPECT_EQ(files, expected);

    const auto& sets = builtinMarkerSets();
    ASSERT_EQ(sets.size(), files.size()) << "a shipped file does not parse, or CMake did not embed it";
    for (std::size_t i = 0; i < sets.size(); ++i) {
        EXPECT_EQ(sets[i].id, files[i]);
        const auto fromFile = parseMarkerSet(slurp(kMarkerSets / (files[i] + ".markerset")), files[i] + ".markerset");
        ASSERT_TRUE(fromFile.ok()) << fromFile.error().describe();
        EXPECT_EQ(fromFile->markers, sets[i].markers) << files[i] << ": the compiled-in text is stale";
        EXPECT_EQ(fromFile->links, sets[i].links) << files[i];
    }
}

TEST(BuiltinMarkerSets, LinksNameOnlyTheSetsMarkersAndJoinThemIntoOneSkeleton)
{
    for (const auto& s : builtinMarkerSets()) {
        SCOPED_TRACE(s.id);
        EXPECT_FALSE(s.name.empty());
        EXPECT_FALSE(s.links.empty());
        EXPECT_FALSE(s.top.empty());
        EXPECT_FALSE(s.bottom.empty());
        const std::set<std::string> names(s.markers.begin(), s.markers.end());
        EXPECT_EQ(names.size(), s.markers.size());
        std::map<std::string, std::string> parent; // union-find over the links
        for (const auto& n : s.markers)
            parent[n] = n;
        const auto root = [&](std::string n) {
            while (parent[n] != n)
                n = parent[n];
            return n;
        };
        for (const auto& [a, b] : s.links) {
            EXPECT_TRUE(names.contains(a)) << a;
            EXPECT_TRUE(names.contains(b)) << b;
            parent[root(a)] = root(b);
        }
        for (const auto& n : s.top)
            EXPECT_TRUE(names.contains(n)) << n;
        for (const auto& n : s.bottom)
            EXPECT_TRUE(names.contains(n)) << n;
        // Every marker has a stick, and the sticks form one connected body.
        const std::string r0 = root(s.markers.front());
        for (const auto& n : s.markers)
            EXPECT_EQ(root(n), r0) << n << " is not joined to " << s.markers.front();
    }
}

// ---- matching on real files ----

TEST(MatchMarkerSet, PlugInGaitSampleIsFullBodyPlugInGait)
{
    const Trial t = load(kSamples / "PiG_Motion-FlatFoot-Hole.c3d");
    const auto m = matchMarkerSet(builtinMarkerSets(), t);
    ASSERT_TRUE(m.has_value());
    EXPECT_EQ(m->setId, "plug-in-gait-full-body");
    EXPECT_EQ(m->matchedMarkers, 35);
    EXPECT_EQ(m->setMarkers, 35);
    EXPECT_EQ(m->links.size(), builtin("plug-in-gait-full-body").links.size());
    const auto labels = linkLabels(t, m->links);
    EXPECT_TRUE(labels.contains("LASI-RASI") || labels.contains("RASI-LASI"));
    for (const auto& [a, b] : m->links) {
        EXPECT_LT(a, b);
        EXPECT_EQ(t.markers[static_cast<std::size_t>(a)].role, PointRole::Marker);
        EXPECT_EQ(t.markers[static_cast<std::size_t>(b)].role, PointRole::Marker);
    }
}

TEST(MatchMarkerSet, CmuSubjectPrefixIsIgnored)
{
    // tests/data/c3d/16_07.c3d: CMU walk, every label "Justin_Nancy:LFHD"-style; CMU's set is Plug-in
    // Gait with extra markers (LFWT, LUPA, ...) and without LASI/LPSI.
    const Trial t = load(kTestData / "c3d" / "16_07.c3d");
    ASSERT_NE(t.markers.front().label.find(':'), std::string::npos);
    const auto m = matchMarkerSet(builtinMarkerSets(), t);
    ASSERT_TRUE(m.has_value());
    EXPECT_EQ(m->setId, "plug-in-gait-full-body");
    EXPECT_GE(m->matchedMarkers, 25);
    const int lfhd = findSceneMarker(t, "LFHD");
    ASSERT_GE(lfhd, 0);
    EXPECT_EQ(t.markers[static_cast<std::size_t>(lfhd)].label, "Justin_Nancy:LFHD");
}

TEST(MatchMarkerSet, PrefixAddedToTheSampleStillMatches)
{
    Trial t = load(kSamples / "PiG_Motion-FlatFoot-Hole.c3d");
    const auto plain = matchMarkerSet(builtinMarkerSets(), t);
    for (auto& mk : t.markers)
        mk.label = "liu:" + mk.label;
    const auto prefixed = matchMarkerSet(builtinMarkerSets(), t);
    ASSERT_TRUE(plain && prefixed);
    EXPECT_EQ(prefixed->setId, plain->setId);
    EXPECT_EQ(prefixed->links, plain->links);
}

TEST(MatchMarkerSet, CaseIsIgnoredWhenNoLabelMatchesExactly)
{
    Trial t = load(kSamples / "PiG_Motion-FlatFoot-Hole.c3d");
    const auto plain = matchMarkerSet(builtinMarkerSets(), t);
    for (auto& mk : t.markers)
        for (char& c : mk.label)
            c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const auto lower = matchMarkerSet(builtinMarkerSets(), t);
    ASSERT_TRUE(plain && lower);
    EXPECT_EQ(lower->setId, "plug-in-gait-full-body");
    EXPECT_EQ(lower->links, plain->links);
    EXPECT_EQ(findSceneMarker(t, "LASI"), t.findMarker("lasi"));
    // Two labels that differ only in case are ambiguous: neither is taken.
    t.markers[static_cast<std::size_t>(t.findMarker("rasi"))].label = "LAsi";
    EXPECT_EQ(findSceneMarker(t, "LASI"), -1);
}

TEST(MatchMarkerSet, UnknownLabelsGiveNoMatch)
{
    Trial t = load(kSamples / "PiG_Motion-FlatFoot-Hole.c3d");
    for (std::size_t i = 0; i < t.markers.size(); ++i)
        t.markers[i].label = "M" + std::to_string(i);
    EXPECT_FALSE(matchMarkerSet(builtinMarkerSets(), t).has_value());
    EXPECT_TRUE(applyLinkEdits(std::nullopt, {}, t).empty());
}

TEST(MatchMarkerSet, TooFewMarkersOfASetGiveNoMatch)
{
    // Keep the 16 lower-body markers' names on only 9 of them (9/16 < kMarkerSetMinFraction).
    Trial t = load(kSamples / "PiG_Motion-FlatFoot-Hole.c3d");
    const std::set<std::string> keep = { "LASI", "RASI", "LPSI", "RPSI", "LKNE", "RKNE", "LANK", "RANK", "LTOE" };
    for (auto& mk : t.markers)
        if (!keep.contains(mk.label))
            mk.label = "x" + mk.label;
    EXPECT_LT(9.0 / 16.0, kMarkerSetMinFraction);
    EXPECT_FALSE(matchMarkerSet(builtinMarkerSets(), t).has_value());
    // One more name brings it to 10/16 and the lower-body set matches.
    for (auto& mk : t.markers)
        if (mk.label == "xRTOE")
            mk.label = "RTOE";
    const auto m = matchMarkerSet(builtinMarkerSets(), t);
    ASSERT_TRUE(m.has_value());
    EXPECT_EQ(m->setId, "plug-in-gait-lower-body");
    EXPECT_EQ(m->matchedMarkers, 10);
}

TEST(MatchMarkerSet, AHandPickedSetIsResolvedBelowTheThreshold)
{
    // The lower-body set on the OptiTrack walk: no name fits, no sticks; on a PiG trial with only the
    // pelvis named, the pelvis sticks.
    const Trial opti = load(kSamples / "walkingOptiTrack.c3d");
    const MarkerSetMatch none = resolveMarkerSet(builtin("plug-in-gait-lower-body"), opti);
    EXPECT_EQ(none.matchedMarkers, 0);
    EXPECT_TRUE(none.links.empty());
    Trial t = load(kSamples / "PiG_Motion-FlatFoot-Hole.c3d");
    for (auto& mk : t.markers)
        if (mk.label != "LASI" && mk.label != "RASI" && mk.label != "LPSI" && mk.label != "RPSI")
            mk.label += "_";
    EXPECT_FALSE(matchMarkerSet(builtinMarkerSets(), t).has_value());
    const MarkerSetMatch pelvis = resolveMarkerSet(builtin("plug-in-gait-lower-body"), t);
    EXPECT_EQ(pelvis.matchedMarkers, 4);
    EXPECT_EQ(pelvis.setId, "plug-in-gait-lower-body");
    EXPECT_EQ(linkLabels(t, pelvis.links).size(), 4u); // LASI-RASI, LPSI-RPSI, LASI-LPSI, RASI-RPSI
}

TEST(MatchMarkerSet, OptiTrackSampleIsItsOwnSet)
{
    const Trial t = load(kSamples / "walkingOptiTrack.c3d");
    const auto m = matchMarkerSet(builtinMarkerSets(), t);
    ASSERT_TRUE(m.has_value());
    EXPECT_EQ(m->setId, "optitrack-lower-limb");
    EXPECT_EQ(m->matchedMarkers, 12);
    EXPECT_EQ(m->links.size(), 16u);
}

TEST(MatchMarkerSet, CgmWandsAndForefootMarkersPickCgm2OverPlugInGait)
{
    // No real CGM 2.x file is available to the project: the PiG sample with the CGM 2.3/2.4 extra
    // markers added (positions copied from the nearest PiG marker; matching looks at names only).
    Trial t = load(kSamples / "PiG_Motion-FlatFoot-Hole.c3d");
    EXPECT_EQ(matchedId(t), "plug-in-gait-full-body") << "PiG alone must not be taken for CGM 2";
    const std::vector<std::pair<std::string, std::string>> extra = { { "LTHAP", "LTHI" }, { "LTHAD", "LTHI" },
        { "LKNM", "LKNE" }, { "LTIAP", "LTIB" }, { "LTIAD", "LTIB" }, { "LMED", "LANK" }, { "LFMH", "LTOE" },
        { "LSMH", "LTOE" }, { "LVMH", "LTOE" }, { "RTHAP", "RTHI" }, { "RTHAD", "RTHI" }, { "RKNM", "RKNE" },
        { "RTIAP", "RTIB" }, { "RTIAD", "RTIB" }, { "RMED", "RANK" }, { "RFMH", "RTOE" }, { "RSMH", "RTOE" },
        { "RVMH", "RTOE" } };
    for (const auto& [name, from] : extra) {
        Marker mk = t.markers[static_cast<std::size_t>(t.findMarker(from))];
        mk.label = name;
        t.markers.push_back(std::move(mk));
    }
    const auto m = matchMarkerSet(builtinMarkerSets(), t);
    ASSERT_TRUE(m.has_value());
    EXPECT_EQ(m->setId, "cgm2");
    EXPECT_EQ(m->matchedMarkers, 53);
    EXPECT_TRUE(linkLabels(t, m->links).contains("LTHAP-LTHAD"));
}

TEST(MatchMarkerSet, SharedPlugInGaitFiles)
{
    const std::vector<std::pair<std::string, std::string>> cases = {
        { "btkdata/PiG/PiG_Motion-FlatFoot-One.c3d", "plug-in-gait-full-body" },
        { "btkdata/PiG/PiG_Motion3_FF.c3d", "plug-in-gait-lower-body" },
        { "pycgm-sampledata/Movement_trial.c3d", "plug-in-gait-full-body" },
        { "cmu-walk/07_01.c3d", "plug-in-gait-full-body" }, // "liu:" prefixes
        { "kineticstoolkit/kinematics_tennis_serve.c3d", "plug-in-gait-full-body" }, // "Derrick:" prefixes
    };
    int seen = 0;
    for (const auto& [file, id] : cases) {
        const auto t = loadShared(file);
        if (!t)
            continue;
        ++seen;
        EXPECT_EQ(matchedId(*t), id) << file;
    }
    if (seen == 0)
        GTEST_SKIP() << "shared data not found at " << kShared;
}

TEST(MatchMarkerSet, SharedOpenSimTrcs)
{
    const std::vector<std::pair<std::string, std::string>> cases = {
        { "opensim-trc/motion_capture_walk.trc", "opensim-rajagopal-2015" },
        { "opensim-trc/subject01_walk1.trc", "opensim-hamner-2010" },
        { "opensim-trc/subject01_static.trc", "opensim-hamner-2010" },
        { "opensim-trc/leg39_swing.trc", "opensim-hamner-2010" },
    };
    int seen = 0;
    for (const auto& [file, id] : cases) {
        const auto t = loadShared(file);
        if (!t)
            continue;
        ++seen;
        EXPECT_EQ(matchedId(*t), id) << file;
    }
    if (seen == 0)
        GTEST_SKIP() << "shared data not found at " << kShared;
    if (const auto t = loadShared("opensim-trc/subject01_static.trc")) {
        const auto m = matchMarkerSet(builtinMarkerSets(), *t);
        ASSERT_TRUE(m.has_value());
        EXPECT_EQ(m->matchedMarkers, 49);
        EXPECT_EQ(m->links.size(), builtin("opensim-hamner-2010").links.size());
    }
}

TEST(MatchMarkerSet, SharedFilesOfOtherProtocolsGiveNoMatch)
{
    const std::vector<std::string> files = { "c3d-org-samples/sample34/AlbertoREAL.c3d", "ezc3d-testfiles/Qualisys.c3d",
        "btkdata/TRC/SprintMotion.trc", "c3d-org-samples/sample01/Eb015pi.c3d" };
    int seen = 0;
    for (const auto& file : files) {
        const auto t = loadShared(file);
        if (!t)
            continue;
        ++seen;
        EXPECT_EQ(matchedId(*t), "(none)") << file;
    }
    if (seen == 0)
        GTEST_SKIP() << "shared data not found at " << kShared;
}

// ---- the user's link edits ----

TEST(LinkEdits, AddAndRemoveByLabel)
{
    Trial t = load(kSamples / "PiG_Motion-FlatFoot-Hole.c3d");
    for (auto& mk : t.markers)
        mk.label = "Subject:" + mk.label; // edits name markers as the set does, without the prefix
    const auto m = matchMarkerSet(builtinMarkerSets(), t);
    ASSERT_TRUE(m.has_value());
    LinkEdits edits;
    edits.removed = { { "RASI", "LASI" }, { "LFHD", "LTOE" } }; // either order; a pair that is no link
    edits.added = { { "LWRA", "LASI" }, { "LFHD", "RFHD" }, { "LASI", "NOPE" }, { "LASI", "LASI" } };
    const auto links = applyLinkEdits(m, edits, t);
    const auto labels = linkLabels(t, links);
    EXPECT_FALSE(labels.contains("Subject:LASI-Subject:RASI"));
    EXPECT_FALSE(labels.contains("Subject:RASI-Subject:LASI"));
    const int lwra = findSceneMarker(t, "LWRA"), lasi = findSceneMarker(t, "LASI");
    EXPECT_TRUE(
        std::find(links.begin(), links.end(), std::pair { std::min(lwra, lasi), std::max(lwra, lasi) }) != links.end());
    // One removed, one added, an existing link added again and the unknown/self pairs ignored.
    EXPECT_EQ(links.size(), m->links.size());
    EXPECT_TRUE(std::is_sorted(links.begin(), links.end()));
    EXPECT_EQ(std::adjacent_find(links.begin(), links.end()), links.end());

    // Without a matched set, the added links alone are drawn.
    const auto only = applyLinkEdits(std::nullopt, edits, t);
    EXPECT_EQ(only.size(), 2u);
}
