// SPDX-License-Identifier: GPL-3.0-or-later
// Vicon Nexus CSV (Trajectories section) reader.
#include "text_test_util.h"

#include <gtest/gtest.h>

using namespace trajfill;
using namespace trajfill::test;

TEST(NexusCsvReader, Nexus2LayoutWithDevicesSectionSubjectPrefixAndUnits)
{
    auto r = readTrialFile(textFixture("nexus2_devices.csv"));
    ASSERT_TRUE(readBy(r, "nexus-csv"));
    const Trial& t = r->trial;
    // Labels are kept as Nexus wrote them, subject prefix included (as in Nexus' own C3D labels).
    ASSERT_TRUE(hasLabels(t, { "Pat:LASI", "Pat:RASI", "*5" }));
    EXPECT_EQ(t.frameCount(), 3u);
    EXPECT_EQ(t.firstFrame, 20);
    EXPECT_DOUBLE_EQ(t.frameRate, 100.0);
    EXPECT_EQ(t.units, "mm");
    EXPECT_DOUBLE_EQ(t.markers[0].traj.z[2], 3.7);
    EXPECT_FALSE(t.markers[1].traj.isValid(1));
    EXPECT_EQ(t.markers[2].traj.validCount(), 1u);
    EXPECT_DOUBLE_EQ(t.markers[2].traj.x[1], 7.0);
    EXPECT_TRUE(hasWarningWith(*r, "Devices"));
    EXPECT_TRUE(hasWarningWith(*r, "Model Outputs"));
}

TEST(NexusCsvReader, Nexus1Layout)
{
    const std::string text = "Title\nDate:\nTime:\nType:\nDescription:,\"\"\nNotes:,\"\"\n\nTRAJECTORIES\n100,Hz\n"
                             ",LFHD,,,RFHD,,,\nField #,X,Y,Z,X,Y,Z,\n1,1,2,3,4,5,6,\n2,1.5,2.5,3.5,,,,\n";
    auto r = readAs("nexus-csv", text);
    ASSERT_TRUE(r.ok()) << r.error().describe();
    const Trial& t = r->trial;
    ASSERT_EQ(t.markers.size(), 2u);
    EXPECT_EQ(t.markers[1].label, "RFHD");
    EXPECT_EQ(t.frameCount(), 2u);
    EXPECT_FALSE(t.markers[1].traj.isValid(1));
    EXPECT_DOUBLE_EQ(t.markers[0].traj.y[1], 2.5);
}

TEST(NexusCsvReader, BrokenInputGivesLineErrors)
{
    auto none = readAs("nexus-csv", "Title\n1,2,3\n", "x.csv");
    ASSERT_FALSE(none.ok());
    EXPECT_NE(none.error().message.find("TRAJECTORIES"), std::string::npos);
    auto rate = readAs("nexus-csv", "TRAJECTORIES\nHz\n", "x.csv");
    ASSERT_FALSE(rate.ok());
    EXPECT_EQ(*rate.error().line, 2);
    auto trunc = readAs("nexus-csv", "TRAJECTORIES\n100,Hz\n,A,,\n", "x.csv");
    ASSERT_FALSE(trunc.ok());
    EXPECT_EQ(trunc.error().code, ErrorCode::Truncated);
    auto bad = readAs("nexus-csv", "TRAJECTORIES\n100,Hz\n,A,,\nField #,X,Y,Z\n1,1,2,3\n2,1,b,3\n", "x.csv");
    ASSERT_FALSE(bad.ok());
    EXPECT_EQ(*bad.error().line, 6);
}

TEST(NexusCsvReader, SampleStaticMatchesItsC3dTwinFacts)
{
    if (!haveShared())
        GTEST_SKIP() << "shared data not present at " << TRAJFILL_SHARED_DATA_DIR;
    // PROVENANCE (pycgm-sampledata): 141 labels, 275 rows, 100 Hz, 0 empty cells.
    // facts-ezc3d.json for Sample_Static.c3d: first frame 1, frame 0 of LFHD = 174.5749, 324.513, 1728.944.
    auto r = readTrialFile(sharedData("pycgm-sampledata/Sample_Static.csv"));
    ASSERT_TRUE(readBy(r, "nexus-csv"));
    const Trial& t = r->trial;
    EXPECT_EQ(t.markers.size(), 141u);
    EXPECT_EQ(t.frameCount(), 275u);
    EXPECT_DOUBLE_EQ(t.frameRate, 100.0);
    EXPECT_EQ(t.firstFrame, 1);
    EXPECT_EQ(missingSamples(t), 0u);
    EXPECT_EQ(t.markers[0].label, "LFHD");
    EXPECT_EQ(t.markers[26].label, "LANK");
    EXPECT_NEAR(t.markers[0].traj.x[0], 174.5749, 1e-4);
    EXPECT_NEAR(t.markers[0].traj.y[0], 324.513, 1e-4);
    EXPECT_NEAR(t.markers[0].traj.z[0], 1728.944, 1e-4);
    EXPECT_NEAR(t.markers[2].traj.x[0], 194.1136, 1e-4);
}
