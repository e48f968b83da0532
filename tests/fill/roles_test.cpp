// SPDX-License-Identifier: GPL-3.0-or-later
// Point roles (trajfill/model/roles.h): each rule on a real file, and their effect on donor choice.
#include <trajfill/fill/donors.h>
#include <trajfill/fill/fill_method.h>
#include <trajfill/io/formats.h>
#include <trajfill/model/roles.h>

#include <cstring>
#include <filesystem>
#include <gtest/gtest.h>
#include <string>

using namespace trajfill;

namespace {

Trial load(const std::string& path)
{
    auto r = readTrialFile(path);
    EXPECT_TRUE(r) << path << ": " << (r ? "" : r.error().message);
    return r ? std::move(r->trial) : Trial {};
}

std::string rolesDir()
{
    return std::string(TRAJFILL_TEST_DATA_DIR) + "/roles/";
}
std::string pigWalk()
{
    return std::string(TRAJFILL_SAMPLES_DIR) + "/PiG_Motion-FlatFoot-Hole.c3d";
}

PointRole roleOf(const Trial& t, const std::string& label)
{
    const int m = t.findMarkerByName(label);
    EXPECT_GE(m, 0) << label;
    return m >= 0 ? t.markers[static_cast<std::size_t>(m)].role : PointRole::Marker;
}

std::string ruleOf(const std::string& label)
{
    const auto r = matchRoleName(label);
    return r ? r->id : "";
}

} // namespace

TEST(PointRoles, PigBonePointsModelOutputsAndCentreOfMassOnThePigWalk)
{
    const Trial t = load(pigWalk());
    EXPECT_EQ(roleOf(t, "LFEO"), PointRole::Virtual); // pig-bone
    EXPECT_EQ(roleOf(t, "PELA"), PointRole::Virtual);
    EXPECT_EQ(roleOf(t, "CentreOfMass"), PointRole::Virtual); // centre-of-mass
    EXPECT_EQ(roleOf(t, "LKneeAngles"), PointRole::ModelOutput);
    EXPECT_EQ(roleOf(t, "LGroundReactionForce"), PointRole::ModelOutput); // not the "ground" rule
    EXPECT_EQ(roleOf(t, "LANK"), PointRole::Marker);
    EXPECT_EQ(roleOf(t, "LASI"), PointRole::Marker);
    // Donors are the physical markers only.
    for (const std::size_t m : physicalMarkers(t))
        EXPECT_EQ(t.markers[m].role, PointRole::Marker) << t.markers[m].label;
}

TEST(PointRoles, JointCentresCentresConstantsAndCopiesOnAViconNexusTrial)
{
    const Trial t = load(rolesDir() + "bigparlove.c3d");
    EXPECT_EQ(ruleOf("LHJC"), "joint-centre");
    EXPECT_EQ(roleOf(t, "LHJC"), PointRole::Virtual);
    EXPECT_EQ(roleOf(t, "RHJC2"), PointRole::Virtual);
    EXPECT_EQ(roleOf(t, "LCalJC"), PointRole::Virtual);
    EXPECT_EQ(ruleOf("LMidCen"), "centre");
    EXPECT_EQ(roleOf(t, "LMidCen"), PointRole::Virtual);
    EXPECT_EQ(roleOf(t, "RKneeAngles"), PointRole::ModelOutput); // listed in POINT:ANGLES
    EXPECT_EQ(roleOf(t, "AXISXGlobal"), PointRole::Constant);
    EXPECT_EQ(roleOf(t, "ORIGINLCal"), PointRole::Duplicate);
    EXPECT_EQ(roleOf(t, "LKneL"), PointRole::Marker);
}

TEST(PointRoles, BitIdenticalCopiesAreDuplicates)
{
    const Trial t = load(rolesDir() + "Sample_Jump2.c3d");
    int duplicates = 0;
    for (std::size_t m = 0; m < t.markers.size(); ++m) {
        if (t.markers[m].role != PointRole::Duplicate)
            continue;
        ++duplicates;
        // The earlier point it copies exists and is bit-identical.
        bool found = false;
        for (std::size_t e = 0; e < m && !found; ++e)
            found = t.markers[e].traj.valid == t.markers[m].traj.valid && t.markers[e].traj.x == t.markers[m].traj.x
                && t.markers[e].traj.y == t.markers[m].traj.y && t.markers[e].traj.z == t.markers[m].traj.z;
        EXPECT_TRUE(found) << t.markers[m].label;
        EXPECT_FALSE(isDonorCandidate(t.markers[m])) << t.markers[m].label;
    }
    EXPECT_EQ(duplicates, 4);
}

TEST(PointRoles, CmuSkeletonPointsAreVirtual)
{
    const Trial t = load(std::string(TRAJFILL_TEST_DATA_DIR) + "/c3d/16_07.c3d");
    EXPECT_EQ(ruleOf("Justin_Nancy:PEL0"), "cmu-bone");
    EXPECT_EQ(roleOf(t, "PEL0"), PointRole::Virtual);
    EXPECT_EQ(roleOf(t, "LHJ0"), PointRole::Virtual);
    EXPECT_EQ(roleOf(t, "LANK"), PointRole::Marker);
    EXPECT_EQ(roleOf(t, "LFWT"), PointRole::Marker);
}

TEST(PointRoles, UnlabelledTrajectoriesInATrc)
{
    const Trial t = load(rolesDir() + "Knee.trc");
    EXPECT_EQ(ruleOf("*Unnamed_58"), "unlabeled");
    EXPECT_EQ(roleOf(t, "*Unnamed_58"), PointRole::Unlabeled);
}

// A TRC whose data rows hold more markers than its header names: the readers name the extra ones Unlabel#N,
// and they are unlabelled points (not donors, not judged by the check), as in BTKData's Gait.trc.
TEST(PointRoles, ColumnsWithoutANameAreUnlabelled)
{
    EXPECT_EQ(ruleOf("Unlabel#34"), "unlabeled");
    EXPECT_EQ(ruleOf("Unlabel#"), "");
    EXPECT_EQ(ruleOf("Unlabel#3a"), "");
    std::string trc =
        "PathFileType\t4\t(X/Y/Z)\tx.trc\n"
        "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
        "100\t100\t20\t1\tmm\t100\t1\t20\n"
        "Frame#\tTime\tLANK\t\t\n"
        "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\n";
    for (int f = 0; f < 20; ++f)
        trc += std::to_string(f + 1) + "\t" + std::to_string(f * 0.01) + "\t" + std::to_string(f) + "\t1\t2\t"
            + std::to_string(2 * f) + "\t3\t4\n";
    std::vector<std::byte> bytes(trc.size());
    std::memcpy(bytes.data(), trc.data(), trc.size());
    auto r = readTrialBytes(bytes, "unnamed.trc", {});
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_EQ(r->trial.markers.size(), 2u);
    EXPECT_EQ(r->trial.markers[0].role, PointRole::Marker);
    EXPECT_EQ(r->trial.markers[1].label, "Unlabel#2");
    EXPECT_EQ(r->trial.markers[1].role, PointRole::Unlabeled);
}

TEST(PointRoles, NameRulesWithoutABundledFile)
{
    EXPECT_EQ(ruleOf("LFEMUR_CGM_2.4O"), "cgm2");
    EXPECT_EQ(ruleOf("LHJC_CGM_2.4"), "cgm2");
    EXPECT_EQ(ruleOf("R_HJC"), "joint-centre");
    EXPECT_EQ(ruleOf("RKneeJoint"), "joint");
    EXPECT_EQ(ruleOf("RHeelGround"), "ground");
    EXPECT_EQ(ruleOf("MidASIS"), "mid");
    EXPECT_EQ(ruleOf("LeftHipCenter"), "centre");
    EXPECT_EQ(ruleOf("pHipOrigin"), "origin");
    EXPECT_EQ(ruleOf("Subject:LKJC"), "joint-centre");
    // Physical markers that look close to a rule.
    for (const char* m : { "R.Midfoot.Sup", "LANK", "R.Forearm", "RFWT", "L.Knee.Med", "LCLA", "Mid" })
        EXPECT_EQ(ruleOf(m), m == std::string("LCLA") ? "pig-bone" : "") << m; // LCLA alone: by name only
}

TEST(PointRoles, LoneBoneCodeIsAPhysicalMarkerInItsTrial)
{
    // "LCLA" names a clavicle marker in some marker sets; without LCLO it is not a PiG bone point.
    Trial t;
    t.frameRate = 100;
    for (const char* l : { "LCLA", "LFEO", "LFEA", "LSHO" }) {
        Marker mk;
        mk.label = l;
        mk.traj.resize(4);
        for (std::int64_t f = 0; f < 4; ++f)
            mk.traj.set(f, static_cast<double>(f) + static_cast<double>(l[1]), static_cast<double>(l[2]), 1.0);
        t.markers.push_back(mk);
    }
    assignPointRoles(t);
    EXPECT_EQ(t.markers[0].role, PointRole::Marker);
    EXPECT_EQ(t.markers[1].role, PointRole::Virtual);
    EXPECT_EQ(t.markers[3].role, PointRole::Marker);
}

TEST(PointRoles, UserOverridesDonorChoice)
{
    Trial t = load(pigWalk());
    const int com = t.findMarkerByName("CentreOfMass");
    const int lank = t.findMarkerByName("LANK");
    ASSERT_GE(com, 0);
    ASSERT_GE(lank, 0);
    EXPECT_TRUE(setDonorUse(t, { "CentreOfMass" }, DonorUse::Always).empty());
    EXPECT_TRUE(setDonorUse(t, { "LANK" }, DonorUse::Never).empty());
    const auto donors = physicalMarkers(t);
    EXPECT_NE(std::find(donors.begin(), donors.end(), static_cast<std::size_t>(com)), donors.end());
    EXPECT_EQ(std::find(donors.begin(), donors.end(), static_cast<std::size_t>(lank)), donors.end());
    EXPECT_EQ(setDonorUse(t, { "NOPE" }, DonorUse::Never), std::vector<std::string> { "NOPE" });
}

TEST(PointRoles, DerivedPointsNeverDonateToPca)
{
    // Blank LKNE for 30 frames: no virtual point (LFEO moves with the knee) may be among the donors.
    Trial t = load(pigWalk());
    const int lkne = t.findMarkerByName("LKNE");
    ASSERT_GE(lkne, 0);
    auto& tr = t.markers[static_cast<std::size_t>(lkne)].traj;
    for (std::int64_t f = 100; f < 130; ++f)
        tr.valid[static_cast<std::size_t>(f)] = 0;
    for (const char* id : { "pca", "local-pca", "rigid-body", "auto" }) {
        const FillMethod* m = builtinFillMethods().find(id);
        ASSERT_NE(m, nullptr) << id;
        auto r = m->fill({ &t, static_cast<std::size_t>(lkne), { 100, 130 }, {} });
        ASSERT_TRUE(r) << id << ": " << r.error().message;
        for (const std::size_t d : r->donors)
            EXPECT_EQ(t.markers[d].role, PointRole::Marker) << id << " used " << t.markers[d].label;
    }
}

TEST(PointRoles, CorpusOriginPointWhenSharedDataIsPresent)
{
    const std::string path = std::string(TRAJFILL_SHARED_DATA_DIR) + "/c3d-org-samples/sample34/AlbertoREAL.c3d";
    if (!std::filesystem::exists(path))
        GTEST_SKIP() << "shared data not present: " << path;
    const Trial t = load(path);
    EXPECT_EQ(roleOf(t, "pHipOrigin"), PointRole::Virtual);
}
