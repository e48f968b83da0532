// SPDX-License-Identifier: GPL-3.0-or-later
// Qualisys QTM TSV (3D export): the real IMUSim exports (tests/data/qtm/PROVENANCE.md), the column-header
// layout, missing samples, events, refusals of 6DOF and 2D exports, damaged input, and write -> read.
#include "text_test_util.h"

#include <gtest/gtest.h>

using namespace trajfill;
using namespace trajfill::test;

namespace {

std::string qtmFixture(const std::string& name)
{
    return std::string(TRAJFILL_TEST_DATA_DIR) + "/qtm/" + name;
}

/// A QTM 2.x-style 3D export with the column-header line, written by hand from the QTM layout.
const std::string kWithColumns = "NO_OF_FRAMES\t4\r\n"
                                 "NO_OF_CAMERAS\t8\r\n"
                                 "NO_OF_MARKERS\t2\r\n"
                                 "FREQUENCY\t200\r\n"
                                 "NO_OF_ANALOG\t0\r\n"
                                 "ANALOG_FREQUENCY\t0\r\n"
                                 "DESCRIPTION\t--\r\n"
                                 "TIME_STAMP\t2019-05-02, 10:01:02.123\t123.45\r\n"
                                 "DATA_INCLUDED\t3D\r\n"
                                 "EVENT\tLeft Foot Strike\t12\t0.055\r\n"
                                 "EVENT\tToe Off\t13\t0.06\r\n"
                                 "MARKER_NAMES\tL ASI\tRASI\r\n"
                                 "TRAJECTORY_TYPES\tMeasured\tMixed\r\n"
                                 "Frame\tTime\tL ASI X\tL ASI Y\tL ASI Z\tRASI X\tRASI Y\tRASI Z\r\n"
                                 "10\t0.045\t1.5\t2.5\t3.5\t-10\t20\t30.25\r\n"
                                 "11\t0.050\t0.000\t0.000\t0.000\t-11\t21\t31\r\n"
                                 "12\t0.055\t1.75\t2.75\t3.75\t\t\t\r\n"
                                 "13\t0.060\t2\t3\t4\r\n";

} // namespace

TEST(QtmTsv, ReadsImuSimStandExport)
{
    const std::string path = qtmFixture("stand_3D.tsv");
    auto r = readTrialFile(path);
    ASSERT_TRUE(readBy(r, "qtm-tsv"));
    const Trial& t = r->trial;
    // Facts from the file's text (PROVENANCE.md): 14 names, 513 rows of 42 fields, 256 Hz, no 0 0 0 sample.
    EXPECT_TRUE(hasLabels(t,
        { "Hip", "Thigh", "Knee Hinge", "Shin", "Ankle", "Upper Leg IMU - 1", "Upper Leg IMU - 2", "Upper Leg IMU - 3",
            "Foot IMU - 1", "Foot IMU - 2", "Foot IMU - 3", "Lower Leg IMU - 1", "Lower Leg IMU - 2",
            "Lower Leg IMU - 3" }));
    EXPECT_EQ(t.frameCount(), 513u);
    EXPECT_DOUBLE_EQ(t.frameRate, 256.0);
    EXPECT_EQ(t.firstFrame, 1);
    EXPECT_EQ(t.units, "mm");
    EXPECT_EQ(missingSamples(t), 0u);
    EXPECT_TRUE(r->warnings.empty()) << r->warnings.front();
    // Row 1, marker Hip: -804.935 123.585 -978.146; row 100, Ankle: -865.677 166.393 -57.327;
    // row 513, Lower Leg IMU - 3: -764.480 257.803 -189.281.
    EXPECT_DOUBLE_EQ(t.markers[0].traj.x[0], -804.935);
    EXPECT_DOUBLE_EQ(t.markers[0].traj.y[0], 123.585);
    EXPECT_DOUBLE_EQ(t.markers[0].traj.z[0], -978.146);
    EXPECT_DOUBLE_EQ(t.markers[4].traj.x[99], -865.677);
    EXPECT_DOUBLE_EQ(t.markers[4].traj.y[99], 166.393);
    EXPECT_DOUBLE_EQ(t.markers[4].traj.z[99], -57.327);
    EXPECT_DOUBLE_EQ(t.markers[13].traj.x[512], -764.480);
    EXPECT_DOUBLE_EQ(t.markers[13].traj.y[512], 257.803);
    EXPECT_DOUBLE_EQ(t.markers[13].traj.z[512], -189.281);
    EXPECT_NE(t.source.detail.find("without Frame/Time columns"), std::string::npos) << t.source.detail;
    EXPECT_NE(t.source.detail.find("3 cameras"), std::string::npos) << t.source.detail;
}

TEST(QtmTsv, Refuses6dofExportNamingTheFile)
{
    const std::string path = qtmFixture("stand_6D_first40.tsv");
    auto r = readTrialFile(path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Unsupported);
    EXPECT_NE(r.error().message.find(path), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("6DOF"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("DATA_INCLUDED 6D"), std::string::npos) << r.error().message;
}

TEST(QtmTsv, Refuses6dofLayoutWithoutDataIncluded)
{
    const std::string s = "NO_OF_FRAMES\t1\nNO_OF_CAMERAS\t3\nNO_OF_BODIES\t1\nFREQUENCY\t100\n"
                          "BODY_NAMES\tFoot\n X\t Y\t Z\t Roll\t Pitch\t Yaw\n1\t2\t3\t4\t5\t6\n";
    auto r = readTrialBytes(asBytes(s), "body.tsv");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Unsupported);
    EXPECT_NE(r.error().message.find("body.tsv"), std::string::npos);
    EXPECT_NE(r.error().message.find("6DOF"), std::string::npos) << r.error().message;
}

TEST(QtmTsv, Refuses2dExport)
{
    const std::string s = "NO_OF_FRAMES\t2\nNO_OF_CAMERAS\t2\nNO_OF_MARKERS\t1\nFREQUENCY\t100\n"
                          "DATA_INCLUDED\t2D\nMARKER_NAMES\tA\n1\t2\t3\t4\n5\t6\t7\t8\n";
    auto r = readTrialBytes(asBytes(s), "cams.tsv");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Unsupported);
    EXPECT_NE(r.error().message.find("cams.tsv"), std::string::npos);
    EXPECT_NE(r.error().message.find("2D export"), std::string::npos) << r.error().message;
}

TEST(QtmTsv, ColumnHeaderLayoutMissingSamplesAndEvents)
{
    auto r = readTrialBytes(asBytes(kWithColumns), "walk.tsv");
    ASSERT_TRUE(readBy(r, "qtm-tsv"));
    const Trial& t = r->trial;
    EXPECT_TRUE(hasLabels(t, { "L ASI", "RASI" }));
    ASSERT_EQ(t.frameCount(), 4u);
    EXPECT_EQ(t.firstFrame, 10);
    EXPECT_DOUBLE_EQ(t.frameRate, 200.0);
    // 0 0 0 (frame 11), empty cells (frame 12) and cells left off (frame 13) are missing.
    EXPECT_TRUE(t.markers[0].traj.valid[0]);
    EXPECT_FALSE(t.markers[0].traj.valid[1]);
    EXPECT_TRUE(t.markers[0].traj.valid[2]);
    EXPECT_DOUBLE_EQ(t.markers[0].traj.z[2], 3.75);
    EXPECT_FALSE(t.markers[1].traj.valid[2]);
    EXPECT_FALSE(t.markers[1].traj.valid[3]);
    EXPECT_DOUBLE_EQ(t.markers[1].traj.z[0], 30.25);
    EXPECT_EQ(missingSamples(t), 3u);
    ASSERT_EQ(t.events.size(), 2u);
    EXPECT_EQ(t.events[0].label, "Left Foot Strike");
    EXPECT_DOUBLE_EQ(t.events[0].time, 0.055);
    EXPECT_EQ(t.events[1].label, "Toe Off");
    EXPECT_NE(t.source.detail.find("with Frame/Time columns"), std::string::npos);
    EXPECT_NE(t.source.detail.find("8 cameras"), std::string::npos);
}

TEST(QtmTsv, HeaderDisagreementsAreWarnings)
{
    std::string s = kWithColumns;
    s.replace(s.find("NO_OF_FRAMES\t4"), 14, "NO_OF_FRAMES\t9");
    s.replace(s.find("NO_OF_MARKERS\t2"), 15, "NO_OF_MARKERS\t3");
    auto r = readTrialBytes(asBytes(s), "walk.tsv");
    ASSERT_TRUE(readBy(r, "qtm-tsv"));
    EXPECT_TRUE(hasWarningWith(*r, "NO_OF_FRAMES 9"));
    EXPECT_TRUE(hasWarningWith(*r, "NO_OF_MARKERS 3"));
}

TEST(QtmTsv, DamagedInputGivesClearErrors)
{
    struct Case
    {
        std::string text;
        const char* needle;
    };
    const Case cases[] = {
        { "NO_OF_FRAMES\t1\nNO_OF_MARKERS\t1\nFREQUENCY\t100\n", "no MARKER_NAMES" },
        { "NO_OF_FRAMES\t1\nNO_OF_MARKERS\t1\nMARKER_NAMES\tA\n1\t2\tx3\n", "field 3 ('x3') is not a number" },
        { "NO_OF_FRAMES\t1\nNO_OF_MARKERS\t1\nMARKER_NAMES\tA\n1\t2\t3\t4\n", "this row has 4 fields" },
        { "NO_OF_FRAMES\t1\nNO_OF_MARKERS\t1\nMARKER_NAMES\tA\nFrame\tTime\tA X\tA Y\n", "do not come in threes" },
        { "NO_OF_FRAMES\t1\nNO_OF_MARKERS\t1\nMARKER_NAMES\tA\nFrame\tTime\tA X\tA Q\tA Z\n", "should be Y" },
        { "NO_OF_FRAMES\t1\nNO_OF_MARKERS\t1\nMARKER_NAMES\tA\nFrame\tTime\tA X\tA Y\tA Z\n1.5\t0\t1\t2\t3\n",
            "frame number '1.5'" },
        { "NO_OF_FRAMES\t1\nDATA_INCLUDED\tforce\nMARKER_NAMES\tA\n", "DATA_INCLUDED is 'force'" },
    };
    for (const auto& c : cases) {
        auto r = format("qtm-tsv").read(asBytes(c.text), "bad.tsv", {});
        ASSERT_FALSE(r.ok()) << c.needle;
        EXPECT_NE(r.error().message.find("bad.tsv"), std::string::npos) << r.error().message;
        EXPECT_NE(r.error().message.find(c.needle), std::string::npos) << r.error().message;
    }
    auto empty = format("qtm-tsv").read(asBytes(std::string()), "empty.tsv", {});
    ASSERT_FALSE(empty.ok());
    EXPECT_EQ(empty.error().code, ErrorCode::Truncated);
}

TEST(QtmTsv, EveryTruncationOfARealFileReadsOrFailsCleanly)
{
    const auto bytes = fileBytes(qtmFixture("stand_3D.tsv"));
    ASSERT_GT(bytes.size(), 4000u);
    const std::string whole(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    const std::size_t namesEnd = whole.find("\r\n", whole.find("MARKER_NAMES"));
    ASSERT_NE(namesEnd, std::string::npos);
    // Every cut inside the header and the first rows, then every 997th byte.
    for (std::size_t cut = 0; cut < whole.size(); cut += (cut < 1500 ? 1 : 997)) {
        const std::string part = whole.substr(0, cut);
        auto r = format("qtm-tsv").read(asBytes(part), "cut.tsv", {});
        if (!r.ok()) {
            EXPECT_NE(r.error().message.find("cut.tsv"), std::string::npos) << cut;
            continue;
        }
        EXPECT_LE(r->trial.frameCount(), 513u) << cut;
        // A cut inside the MARKER_NAMES line leaves the names before it; after it, all 14.
        EXPECT_LE(r->trial.markers.size(), 14u) << cut;
        if (cut >= namesEnd) {
            EXPECT_EQ(r->trial.markers.size(), 14u) << cut;
        }
    }
}

TEST(QtmTsv, ProgressAndCancel)
{
    std::string s = kWithColumns;
    for (int i = 14; i < 60000; ++i)
        s += std::to_string(i) + "\t0\t1\t2\t3\t4\t5\t6\r\n";
    (void)readWithProgressThenCancel("qtm-tsv", s, "long.tsv");
}

namespace {

Trial roundTripTrial()
{
    Trial t = makeTrial(
        300, { "LASI", "R ASI", "Subject:LKNE", "x\ty" },
        [](std::size_t m, std::size_t i) {
            const double a = static_cast<double>(i) * 0.0137 + static_cast<double>(m);
            return std::array<double, 3> { 123.456789012345 * std::cos(a) + 0.1 / 3.0, -987.654321 * std::sin(a),
                1e-7 + static_cast<double>(i) / 7.0 };
        },
        119.88);
    t.firstFrame = -4;
    punch(t, 0, 10, 25);
    punch(t, 2, 0, 3);
    punch(t, 3, 290, 300);
    Event e;
    e.label = "Foot Strike";
    e.time = 0.1 / 3.0;
    t.events.push_back(e);
    return t;
}

void expectSameSamples(const Trial& a, const Trial& b, const std::string& what)
{
    expectSameLayout(a, b, what);
    for (std::size_t m = 0; m < a.markers.size(); ++m) {
        EXPECT_EQ(a.markers[m].label, b.markers[m].label) << what;
        for (std::size_t i = 0; i < a.frameCount(); ++i) {
            ASSERT_EQ(a.markers[m].traj.valid[i], b.markers[m].traj.valid[i])
                << what << " marker " << m << " frame " << i;
            if (!a.markers[m].traj.valid[i])
                continue;
            // Bit for bit: the writer's exact text reads back to the same double.
            ASSERT_EQ(a.markers[m].traj.x[i], b.markers[m].traj.x[i]) << what << " marker " << m << " frame " << i;
            ASSERT_EQ(a.markers[m].traj.y[i], b.markers[m].traj.y[i]) << what;
            ASSERT_EQ(a.markers[m].traj.z[i], b.markers[m].traj.z[i]) << what;
        }
    }
}

} // namespace

TEST(QtmTsv, WriteThenReadIsLossless)
{
    const Trial t = roundTripTrial();
    for (MissingStyle ms : { MissingStyle::Empty, MissingStyle::Zero }) {
        WriteOptions o;
        o.missing = ms;
        const std::string s = writeAs("qtm-tsv", t, o);
        auto r = readTrialBytes(asBytes(s), "out.dat");
        ASSERT_TRUE(readBy(r, "qtm-tsv"));
        expectSameSamples(t, r->trial, ms == MissingStyle::Zero ? "zero" : "empty");
        EXPECT_EQ(r->trial.units, "mm");
        ASSERT_EQ(r->trial.events.size(), 1u);
        EXPECT_EQ(r->trial.events[0].label, "Foot Strike");
        EXPECT_EQ(r->trial.events[0].time, 0.1 / 3.0);
        EXPECT_TRUE(r->warnings.empty()) << r->warnings.front();
    }
}

TEST(QtmTsv, WrittenFileHasTheQtmLayout)
{
    Trial t = makeHelix(3, 2, 100.0);
    t.markers[1].traj.clear(1);
    const std::string s = writeAs("qtm-tsv", t);
    // The lines a QTM reader looks for, in QTM's order.
    const char* lines[] = { "NO_OF_FRAMES\t3\n", "NO_OF_MARKERS\t2\n", "FREQUENCY\t100\n", "DATA_INCLUDED\t3D\n",
        "MARKER_NAMES\tM1\tM2\n", "Frame\tTime\tM1 X\tM1 Y\tM1 Z\tM2 X\tM2 Y\tM2 Z\n" };
    std::size_t at = 0;
    for (const char* l : lines) {
        const auto p = s.find(l, at);
        ASSERT_NE(p, std::string::npos) << l;
        at = p;
    }
    // Frame 2 (index 1): frame number, time 0.01, M1's sample, M2 missing (empty cells).
    EXPECT_NE(s.find("\n2\t0.01\t99.87502603949663\t4.997916927067833\t0.5\t\t\t\n"), std::string::npos) << s;
}

TEST(QtmTsv, WriterScalesMetresAndRefusesWhatItCannotWrite)
{
    Trial t = makeHelix(5, 1);
    t.units = "m";
    std::vector<std::string> warnings;
    WriteOptions o;
    o.warnings = &warnings;
    const std::string s = writeAs("qtm-tsv", t, o);
    auto r = readTrialBytes(asBytes(s), "m.tsv");
    ASSERT_TRUE(r.ok());
    EXPECT_DOUBLE_EQ(r->trial.markers[0].traj.x[0], t.markers[0].traj.x[0] * 1000.0);
    EXPECT_EQ(warnings.size(), 1u);

    Trial noRate = makeHelix(5, 1);
    noRate.frameRate = 0;
    std::vector<std::byte> out;
    EXPECT_FALSE(format("qtm-tsv").write(noRate, out, {}).ok());
    Trial inches = makeHelix(5, 1);
    inches.units = "in";
    EXPECT_FALSE(format("qtm-tsv").write(inches, out, {}).ok());
}

TEST(QtmTsv, TsvPathsAreWrittenAsQtm)
{
    const TrialFormat* f = builtinFormats().writerForPath("/tmp/out/trial.TSV");
    ASSERT_NE(f, nullptr);
    EXPECT_EQ(f->id(), "qtm-tsv");
}

TEST(QtmTsv, WriteBackKeepsTheHeaderAndTheTimeColumn)
{
    // The real export: its NO_OF_CAMERAS, DESCRIPTION and TIME_STAMP lines come back as they were read.
    auto real = readTrialFile(qtmFixture("stand_3D.tsv"));
    ASSERT_TRUE(real.ok());
    const std::string s = writeAs("qtm-tsv", real->trial);
    for (const char* line : { "NO_OF_FRAMES\t513\n", "NO_OF_CAMERAS\t3\n", "NO_OF_MARKERS\t14\n", "FREQUENCY\t256\n",
             "DESCRIPTION\t--\n", "TIME_STAMP\t2010-10-13, 17:05:42\t112096.15739514\n", "DATA_INCLUDED\t3D\n" })
        EXPECT_NE(s.find(line), std::string::npos) << line;
    auto back = readTrialBytes(asBytes(s), "back.tsv");
    ASSERT_TRUE(readBy(back, "qtm-tsv"));
    expectSameSamples(real->trial, back->trial, "stand_3D");

    // The 2.x layout: the Time column as read (0.045 at frame 10 of a 200 Hz take, not (10 - 1) / 200),
    // TRAJECTORY_TYPES while the markers are those read.
    auto r = readTrialBytes(asBytes(kWithColumns), "walk.tsv");
    ASSERT_TRUE(r.ok());
    const std::string w = writeAs("qtm-tsv", r->trial);
    EXPECT_NE(w.find("\n10\t0.045\t1.5\t2.5\t3.5\t-10\t20\t30.25\n"), std::string::npos) << w;
    EXPECT_NE(w.find("\n13\t0.06\t2\t3\t4\t\t\t\n"), std::string::npos) << w;
    EXPECT_NE(w.find("TRAJECTORY_TYPES\tMeasured\tMixed\n"), std::string::npos) << w;
    EXPECT_NE(w.find("NO_OF_CAMERAS\t8\n"), std::string::npos) << w;
    auto again = readTrialBytes(asBytes(w), "again.tsv");
    ASSERT_TRUE(again.ok());
    ASSERT_TRUE(again->trial.text.has_value());
    EXPECT_EQ(again->trial.text->times, (std::vector<double> { 0.045, 0.050, 0.055, 0.060 }));
    // A trial with a marker less no longer matches TRAJECTORY_TYPES: not written.
    Trial fewer = r->trial;
    fewer.markers.pop_back();
    EXPECT_EQ(writeAs("qtm-tsv", fewer).find("TRAJECTORY_TYPES"), std::string::npos);
}
