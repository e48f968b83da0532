// SPDX-License-Identifier: GPL-3.0-or-later
// Plain numeric CSV reader and writer.
#include "text_test_util.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace trajfill;
using namespace trajfill::test;

TEST(CsvReader, GaitRawMatchesProvenance)
{
    // PROVENANCE (mogapfill): header-less, 13 markers, 142 rows, 303 NaN cells (all in whole triplets: 101 samples).
    auto r = readTrialFile(textFixture("gait-raw.csv"));
    ASSERT_TRUE(readBy(r, "csv"));
    const Trial& t = r->trial;
    ASSERT_EQ(t.markers.size(), 13u);
    EXPECT_EQ(t.markers[0].label, "M1");
    EXPECT_EQ(t.markers[12].label, "M13");
    EXPECT_EQ(t.frameCount(), 142u);
    EXPECT_EQ(missingSamples(t) * 3, 303u);
    // Unknown rate: 100 Hz with a warning.
    EXPECT_DOUBLE_EQ(t.frameRate, 100.0);
    EXPECT_TRUE(hasWarningWith(*r, "100 Hz"));
    EXPECT_DOUBLE_EQ(t.markers[0].traj.x[0], -479.801);
}

TEST(CsvReader, HeaderWithFrameTimeAndSemicolons)
{
    auto r = readTrialFile(textFixture("csv_header_semicolon.csv"));
    ASSERT_TRUE(readBy(r, "csv"));
    const Trial& t = r->trial;
    ASSERT_TRUE(hasLabels(t, { "LASI", "RASI" }));
    EXPECT_EQ(t.firstFrame, 5);
    EXPECT_DOUBLE_EQ(t.frameRate, 50.0);
    EXPECT_FALSE(t.markers[1].traj.isValid(1)); // empty cells
    EXPECT_FALSE(t.markers[1].traj.isValid(2)); // NaN
    EXPECT_TRUE(t.markers[1].traj.isValid(3));
    EXPECT_DOUBLE_EQ(t.markers[1].traj.z[3], 6.3);
    EXPECT_FALSE(hasWarningWith(*r, "Hz"));
}

TEST(CsvReader, SpacesAndLowerCaseNan)
{
    auto r = readTrialFile(textFixture("csv_spaces_nan.txt"));
    ASSERT_TRUE(r.ok()) << r.error().describe();
    const Trial& t = r->trial;
    ASSERT_EQ(t.markers.size(), 2u);
    EXPECT_EQ(t.frameCount(), 3u);
    EXPECT_EQ(missingSamples(t), 2u);
    EXPECT_DOUBLE_EQ(t.markers[0].traj.x[2], 1.2);
}

TEST(CsvReader, ColumnsNotAMultipleOfThreeIsAnError)
{
    auto r = readAs("csv", "1\t2\t3\t4\n5\t6\t7\t8\n", "four.txt");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Malformed);
    EXPECT_NE(r.error().message.find("multiple of 3"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("four.txt"), std::string::npos);
    // Also through detection, from the committed file.
    auto f = readTrialFile(textFixture("csv_four_columns.txt"));
    ASSERT_FALSE(f.ok());
    EXPECT_NE(f.error().message.find("multiple of 3"), std::string::npos) << f.error().message;
}

TEST(CsvReader, BadCellNamesLineAndColumn)
{
    auto r = readAs("csv", "1,2,3\n4,x5,6\n", "b.csv");
    ASSERT_FALSE(r.ok());
    ASSERT_TRUE(r.error().line.has_value());
    EXPECT_EQ(*r.error().line, 2);
    EXPECT_NE(r.error().message.find("column 2"), std::string::npos) << r.error().message;
    auto wide = readAs("csv", "1,2,3\n4,5,6,7,8,9\n", "w.csv");
    ASSERT_FALSE(wide.ok());
    EXPECT_EQ(*wide.error().line, 2);
}

TEST(CsvWriter, FrameTimeLabelColumns)
{
    Trial t = makeHelix(3, 2, 200.0);
    t.markers[0].label = "LASI";
    t.firstFrame = 11;
    punch(t, 1, 0, 1);
    const std::string s = writeAs("csv", t);
    EXPECT_EQ(s.rfind("Frame,Time,LASI_X,LASI_Y,LASI_Z,M2_X,M2_Y,M2_Z\n", 0), 0u) << s;
    EXPECT_NE(s.find("\n11,0.05,"), std::string::npos) << s;
    EXPECT_NE(s.find(",,,\n12,"), std::string::npos) << s;
    WriteOptions o;
    o.missing = MissingStyle::Zero;
    EXPECT_NE(writeAs("csv", t, o).find(",NaN,NaN,NaN\n12,"), std::string::npos);
}
