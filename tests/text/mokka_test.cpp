// SPDX-License-Identifier: GPL-3.0-or-later
// Mokka "ASCII / Text files" reader and writer (layout: /work/shared/docs/formats.md, Mokka section).
#include "text_test_util.h"

#include <gtest/gtest.h>

using namespace trajfill;
using namespace trajfill::test;

TEST(MokkaReader, FormatsDocExampleWithHeaderEventsAndZeroGaps)
{
    auto r = readTrialFile(textFixture("mokka_comma.txt"));
    ASSERT_TRUE(readBy(r, "mokka"));
    const Trial& t = r->trial;
    ASSERT_TRUE(hasLabels(t, { "LBHD", "LANK" }));
    EXPECT_EQ(t.frameCount(), 3u);
    EXPECT_DOUBLE_EQ(t.frameRate, 100.0);
    EXPECT_EQ(t.firstFrame, 1);
    EXPECT_EQ(t.units, "mm");
    EXPECT_DOUBLE_EQ(t.markers[0].traj.x[0], -131.2);
    EXPECT_DOUBLE_EQ(t.markers[1].traj.z[2], 97.2);
    // "0,0,0" is Mokka's missing sample.
    EXPECT_TRUE(t.markers[1].traj.isValid(0));
    EXPECT_FALSE(t.markers[1].traj.isValid(1));
    EXPECT_TRUE(t.markers[1].traj.isValid(2));
    // Events: Left_Foot Strike at 0.01, General_Event at 0.005 and 0.02; sorted by time.
    ASSERT_EQ(t.events.size(), 3u);
    EXPECT_EQ(t.events[0].context, "General");
    EXPECT_EQ(t.events[0].label, "Event");
    EXPECT_DOUBLE_EQ(t.events[0].time, 0.005);
    EXPECT_EQ(t.events[1].context, "Left");
    EXPECT_EQ(t.events[1].label, "Foot Strike");
    EXPECT_DOUBLE_EQ(t.events[1].time, 0.01);
    EXPECT_DOUBLE_EQ(t.events[2].time, 0.02);
    EXPECT_TRUE(r->warnings.empty()) << r->warnings.front();
}

TEST(MokkaReader, SemicolonNoHeaderCrlfEmptyCellGaps)
{
    auto r = readTrialFile(textFixture("mokka_semicolon_noheader.txt"));
    ASSERT_TRUE(readBy(r, "mokka"));
    const Trial& t = r->trial;
    ASSERT_EQ(t.markers.size(), 3u);
    EXPECT_EQ(t.markers[1].label, "LWRA");
    EXPECT_EQ(t.frameCount(), 4u);
    // Rate from the time column (0.01 s steps), first frame from time * rate + 1 (1.47 s -> 148).
    EXPECT_DOUBLE_EQ(t.frameRate, 100.0);
    EXPECT_EQ(t.firstFrame, 148);
    EXPECT_FALSE(t.markers[1].traj.isValid(0));
    EXPECT_FALSE(t.markers[1].traj.isValid(1));
    EXPECT_TRUE(t.markers[1].traj.isValid(2));
    EXPECT_FALSE(t.markers[2].traj.isValid(2));
    EXPECT_DOUBLE_EQ(t.markers[2].traj.y[1], 2.5);
    EXPECT_EQ(missingSamples(t), 3u);
}

TEST(MokkaReader, TabWithNamesContainingSpacesAndAnalogBlock)
{
    auto r = readTrialFile(textFixture("mokka_tab_analog.txt"));
    ASSERT_TRUE(r.ok()) << r.error().describe();
    const Trial& t = r->trial;
    ASSERT_TRUE(hasLabels(t, { "r asis", "l asis" }));
    EXPECT_EQ(t.units, "m");
    EXPECT_DOUBLE_EQ(t.frameRate, 50.0);
    EXPECT_EQ(t.firstFrame, 5);
    EXPECT_FALSE(t.markers[1].traj.isValid(1));
    ASSERT_EQ(t.analog.channelCount(), 2u);
    EXPECT_EQ(t.analog.labels[1], "Force Z");
    EXPECT_EQ(t.analog.units[0], "V");
    EXPECT_DOUBLE_EQ(t.analog.rate, 100.0);
    EXPECT_EQ(t.analog.samplesPerFrame, 2);
    ASSERT_EQ(t.analog.channels[0].size(), 4u);
    EXPECT_FLOAT_EQ(t.analog.channels[0][3], -0.004f);
    EXPECT_FLOAT_EQ(t.analog.channels[1][2], 102.5f);
}

TEST(MokkaReader, AnySeparatorString)
{
    auto r = readTrialFile(textFixture("mokka_other_separator.txt"));
    ASSERT_TRUE(r.ok()) << r.error().describe();
    const Trial& t = r->trial;
    ASSERT_TRUE(hasLabels(t, { "M1", "M2" }));
    EXPECT_DOUBLE_EQ(t.frameRate, 25.0);
    EXPECT_EQ(t.firstFrame, 1);
    EXPECT_FALSE(t.markers[1].traj.isValid(1));
    EXPECT_DOUBLE_EQ(t.markers[1].traj.z[2], 6.2);
}

TEST(MokkaReader, SubjectPrefixedEventNames)
{
    const std::string text = "Jane_Right_Foot Off,0.5\nLeft_Foot Strike,0.25\nJumped,0.75\n\n"
                             "Time,A,,\ns,mm,mm,mm\n,X,Y,Z\n0,1,2,3\n0.01,1,2,3\n\n";
    auto r = readAs("mokka", text);
    ASSERT_TRUE(r.ok()) << r.error().describe();
    const auto& ev = r->trial.events;
    ASSERT_EQ(ev.size(), 3u);
    EXPECT_EQ(ev[0].context, "Left");
    EXPECT_EQ(ev[1].subject, "Jane");
    EXPECT_EQ(ev[1].context, "Right");
    EXPECT_EQ(ev[1].label, "Foot Off");
    EXPECT_EQ(ev[2].context, "");
    EXPECT_EQ(ev[2].label, "Jumped");
}

TEST(MokkaReader, BrokenInputGivesLineErrors)
{
    auto none = readAs("mokka", "hello\nworld\n", "n.txt");
    ASSERT_FALSE(none.ok());
    EXPECT_NE(none.error().message.find("n.txt"), std::string::npos);

    auto bad = readAs("mokka", "Time,A,,\ns,mm,mm,mm\n,X,Y,Z\n0,1,2,3\n0.01,1,zz,3\n", "b.txt");
    ASSERT_FALSE(bad.ok());
    EXPECT_EQ(bad.error().code, ErrorCode::Malformed);
    ASSERT_TRUE(bad.error().line.has_value());
    EXPECT_EQ(*bad.error().line, 5);
    EXPECT_NE(bad.error().message.find("zz"), std::string::npos);

    auto wide = readAs("mokka", "Time,A,,\ns,mm,mm,mm\n,X,Y,Z\n0,1,2,3,4,5,6\n", "w.txt");
    ASSERT_FALSE(wide.ok());
    EXPECT_EQ(*wide.error().line, 4);

    auto empty = readAs("mokka", "", "e.txt");
    ASSERT_FALSE(empty.ok());
    EXPECT_EQ(empty.error().code, ErrorCode::Truncated);
}

TEST(MokkaWriter, ExactlyMokkaLayout)
{
    // The formats.md example, built in code: written text must equal Mokka's layout byte for byte.
    Trial t;
    t.frameRate = 100;
    t.firstFrame = 1;
    t.analog.rate = 1000;
    const double lbhd[3][3] = { { -131.2, 323.5, 1420.1 }, { -129.8, 323.6, 1420.3 }, { -128.4, 323.7, 1420.4 } };
    const double lank[3][3] = { { -258.4, 348.2, 97.3 }, { 0, 0, 0 }, { -256.9, 348.1, 97.2 } };
    for (const char* name : { "LBHD", "LANK" }) {
        Marker m;
        m.label = name;
        m.traj.resize(3);
        t.markers.push_back(m);
    }
    for (int i = 0; i < 3; ++i) {
        t.markers[0].traj.set(i, lbhd[i][0], lbhd[i][1], lbhd[i][2]);
        if (i != 1)
            t.markers[1].traj.set(i, lank[i][0], lank[i][1], lank[i][2]);
    }
    Event e;
    e.context = "Left";
    e.label = "Foot Strike";
    e.time = 0.01;
    t.events.push_back(e);
    WriteOptions o;
    o.separator = ",";
    o.missing = MissingStyle::Zero;
    const std::string expected = "Frame number,3\nFirst frame,1\nPoint frequency,100\nAnalog frequency,1000\n\n"
                                 "Left_Foot Strike,0.01\n\n"
                                 "Time,LBHD,,,LANK,,\ns,mm,mm,mm,mm,mm,mm\n,X,Y,Z,X,Y,Z\n"
                                 "0,-131.2,323.5,1420.1,-258.4,348.2,97.3\n"
                                 "0.01,-129.8,323.6,1420.3,0,0,0\n"
                                 "0.02,-128.4,323.7,1420.4,-256.9,348.1,97.2\n\n";
    EXPECT_EQ(writeAs("mokka", t, o), expected);
    // Empty-cell style for the same trial.
    o.missing = MissingStyle::Empty;
    const std::string s = writeAs("mokka", t, o);
    EXPECT_NE(s.find("0.01,-129.8,323.6,1420.3,,,\n"), std::string::npos) << s;
}

TEST(MokkaWriter, DefaultStreamNumberFormat)
{
    // Mokka's 6 significant digits, shortest of fixed/exponent: 1234.57, 0.0166667, 1e-05.
    Trial t;
    t.frameRate = 60;
    Marker m;
    m.label = "A";
    m.traj.resize(2);
    m.traj.set(0, 1234.5678, 0.01666666666, 0.00001);
    m.traj.set(1, 1, 2, 3);
    t.markers.push_back(m);
    WriteOptions o;
    o.precision = 6;
    const std::string s = writeAs("mokka", t, o);
    EXPECT_NE(s.find("\n0,1234.57,0.0166667,1e-05\n"), std::string::npos) << s;
    EXPECT_NE(s.find("\n0.0166667,1,2,3\n"), std::string::npos) << s;
    // The default is exact: the shortest text that reads back to the same double.
    const std::string exact = writeAs("mokka", t);
    EXPECT_NE(exact.find("\n0,1234.5678,0.01666666666,1e-05\n"), std::string::npos) << exact;
    EXPECT_NE(exact.find("\n0.016666666666666666,1,2,3\n"), std::string::npos) << exact;
    o.precision = 3;
    EXPECT_NE(writeAs("mokka", t, o).find("\n0,1.23e+03,0.0167,1e-05\n"), std::string::npos);
}

TEST(MokkaWriter, RefusesSeparatorsThatCannotBeReadBack)
{
    Trial t = makeHelix(2, 1);
    for (const char* sep : { "", "1", "a", ".", "-", "\n" }) {
        WriteOptions o;
        o.separator = sep;
        std::vector<std::byte> out;
        auto st = format("mokka").write(t, out, o);
        EXPECT_FALSE(st.ok()) << "separator '" << sep << "'";
    }
}

TEST(MokkaReader, AnalogBlockRightAfterThePointsWithoutEmptyLine)
{
    const std::string text = "Time,A,,\ns,mm,mm,mm\n,X,Y,Z\n0,1,2,3\n0.5,1,2,3\n"
                             "Time,EMG\ns,V\n0,0.5\n0.25,0.75\n0.5,1\n0.75,1.25\n";
    auto r = readAs("mokka", text);
    ASSERT_TRUE(r.ok()) << r.error().describe();
    EXPECT_EQ(r->trial.frameCount(), 2u);
    EXPECT_DOUBLE_EQ(r->trial.frameRate, 2.0);
    ASSERT_EQ(r->trial.analog.channelCount(), 1u);
    EXPECT_DOUBLE_EQ(r->trial.analog.rate, 4.0);
    EXPECT_EQ(r->trial.analog.samplesPerFrame, 2);
    EXPECT_FLOAT_EQ(r->trial.analog.channels[0][3], 1.25f);
}
