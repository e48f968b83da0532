// SPDX-License-Identifier: GPL-3.0-or-later
// TRC reader and writer. Expected facts of real files come from tests/data/text/PROVENANCE.md
// (copied from the BTKData PROVENANCE table) and from an independent C3D reader's view of the C3D twin.
#include "text_test_util.h"

#include <trajfill/gaps/gaps.h>

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>

using namespace trajfill;
using namespace trajfill::test;

namespace {

Result<ReadOutcome> readFixture(const std::string& name)
{
    return readTrialFile(textFixture(name));
}

} // namespace

TEST(TrcReader, Res16bitsMatchesProvenance)
{
    // PROVENANCE: 44 labels (hdr NumMarkers=44), 100 rows, 100 Hz, 2 markers with gaps, 5 missing samples, CRLF.
    auto r = readFixture("Res16bits.trc");
    ASSERT_TRUE(readBy(r, "trc"));
    const Trial& t = r->trial;
    EXPECT_EQ(t.markers.size(), 44u);
    EXPECT_EQ(t.frameCount(), 100u);
    EXPECT_DOUBLE_EQ(t.frameRate, 100.0);
    EXPECT_EQ(t.firstFrame, 1);
    EXPECT_EQ(t.units, "mm");
    EXPECT_EQ(missingSamples(t), 5u);
    std::size_t withGaps = 0;
    for (const auto& s : summarizeGaps(t))
        withGaps += s.missing > 0;
    EXPECT_EQ(withGaps, 2u);
    EXPECT_EQ(t.markers.front().label, "R.TETE");
    EXPECT_EQ(t.markers.back().label, "L.HAL");
    // The C3D twin's first frame as an independent reader sees it (facts-ezc3d.json, 4 decimals).
    EXPECT_NEAR(t.markers[0].traj.x[0], 221.4938, 1e-4);
    EXPECT_NEAR(t.markers[0].traj.y[0], -284.7055, 1e-4);
    EXPECT_NEAR(t.markers[2].traj.z[0], 1435.6659, 1e-4);
    EXPECT_TRUE(r->warnings.empty()) << r->warnings.front();
}

TEST(TrcReader, GaitHeaderNumMarkersDisagreesAndGapsAreEmptyFields)
{
    // PROVENANCE: 33 labels (hdr NumMarkers=66), 487 rows, 100 Hz, 33 markers with gaps, 7306 missing samples.
    auto r = readFixture("Gait.trc");
    ASSERT_TRUE(r.ok()) << r.error().describe();
    const Trial& t = r->trial;
    EXPECT_EQ(t.frameCount(), 487u);
    EXPECT_DOUBLE_EQ(t.frameRate, 100.0);
    ASSERT_GE(t.markers.size(), 33u);
    EXPECT_EQ(t.markers[0].label, "R.Shoulder");
    EXPECT_EQ(t.markers[32].label, "PX");
    EXPECT_EQ(missingSamples(t, 33), 7306u);
    for (std::size_t m = 0; m < 33; ++m)
        EXPECT_LT(t.markers[m].traj.validCount(), 487u) << t.markers[m].label;
    EXPECT_TRUE(hasWarningWith(*r, "NumMarkers=66")) << "the disagreement must be reported";
    // Rows carry more triplets than the 33 names: BTK-style extra markers.
    if (t.markers.size() > 33) {
        EXPECT_EQ(t.markers[33].label, "Unlabel#34");
        EXPECT_TRUE(hasWarningWith(*r, "Unlabel#34"));
    }
}

TEST(TrcReader, BrokenFilesGiveErrorsNamingTheFile)
{
    auto e = readFixture("Empty.trc");
    ASSERT_FALSE(e.ok());
    EXPECT_NE(e.error().message.find("Empty.trc"), std::string::npos) << e.error().message;
    // The TRC reader itself (not only file detection) rejects an empty input.
    auto e2 = readAs("trc", "", "Empty.trc");
    ASSERT_FALSE(e2.ok());
    EXPECT_EQ(e2.error().code, ErrorCode::Truncated);

    auto t = readFixture("Truncated.trc");
    ASSERT_FALSE(t.ok());
    EXPECT_EQ(t.error().code, ErrorCode::Truncated);
    EXPECT_NE(t.error().message.find("Truncated.trc"), std::string::npos) << t.error().message;
    ASSERT_TRUE(t.error().line.has_value());
    EXPECT_EQ(*t.error().line, 2);
}

TEST(TrcReader, SpaceSeparatedCrlfWithNaNAndMetres)
{
    auto r = readFixture("trc_space_crlf.trc");
    ASSERT_TRUE(r.ok()) << r.error().describe();
    const Trial& t = r->trial;
    ASSERT_TRUE(hasLabels(t, { "A", "B" }));
    EXPECT_EQ(t.frameCount(), 4u);
    EXPECT_DOUBLE_EQ(t.frameRate, 50.0);
    EXPECT_EQ(t.units, "m");
    EXPECT_FALSE(t.markers[1].traj.isValid(1));
    EXPECT_TRUE(t.markers[1].traj.isValid(2));
    EXPECT_DOUBLE_EQ(t.markers[0].traj.y[3], 0.23);
    EXPECT_DOUBLE_EQ(t.markers[1].traj.z[3], 3.3);
}

TEST(TrcReader, HeaderDisagreementsFrameOffsetNegativeTimeAndExtraTriplets)
{
    auto r = readFixture("trc_header_disagree.trc");
    ASSERT_TRUE(r.ok()) << r.error().describe();
    const Trial& t = r->trial;
    // Two named markers plus one unnamed triplet in the second row.
    ASSERT_TRUE(hasLabels(t, { "LASI", "RASI", "Unlabel#3" }));
    EXPECT_EQ(t.frameCount(), 4u);
    EXPECT_EQ(t.firstFrame, 10);
    EXPECT_DOUBLE_EQ(t.frameRate, 120.0);
    // LASI: missing (empty fields) in frames 11 and 12.
    EXPECT_TRUE(t.markers[0].traj.isValid(0));
    EXPECT_FALSE(t.markers[0].traj.isValid(1));
    EXPECT_FALSE(t.markers[0].traj.isValid(2));
    EXPECT_TRUE(t.markers[0].traj.isValid(3));
    EXPECT_DOUBLE_EQ(t.markers[0].traj.x[3], 1.8);
    // The trailing " " field after the last Z does not break the row.
    EXPECT_DOUBLE_EQ(t.markers[1].traj.z[3], 33.0);
    // Unlabel#3 appears only in the second row.
    EXPECT_EQ(t.markers[2].traj.validCount(), 1u);
    EXPECT_DOUBLE_EQ(t.markers[2].traj.y[1], 8.0);
    EXPECT_TRUE(hasWarningWith(*r, "NumMarkers=5"));
    EXPECT_TRUE(hasWarningWith(*r, "NumFrames=9"));
}

TEST(TrcReader, BadNumberNamesLineAndField)
{
    const std::string text =
        "PathFileType\t4\t(X/Y/Z)\tx.trc\n"
        "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
        "100\t100\t2\t1\tmm\t100\t1\t2\n"
        "Frame#\tTime\tM\t\t\n"
        "\t\tX1\tY1\tZ1\n"
        "\n"
        "1\t0\t1\t2\t3\n"
        "2\t0.01\t1\tabc\t3\n";
    auto r = readAs("trc", text, "bad.trc");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Malformed);
    ASSERT_TRUE(r.error().line.has_value());
    EXPECT_EQ(*r.error().line, 8);
    EXPECT_NE(r.error().message.find("bad.trc"), std::string::npos);
    EXPECT_NE(r.error().message.find("abc"), std::string::npos);
}

TEST(TrcReader, HugeRowDoesNotAllocateBeyondTheFileSize)
{
    // Many frames, then one row with a huge number of (empty) triplets: the reader must refuse,
    // not allocate markers x frames samples.
    std::string text = "PathFileType\t4\n"
                       "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n"
                       "100\t100\t1000000000000\t1\tmm\n"
                       "Frame#\tTime\tM\n"
                       "\t\tX1\tY1\tZ1\n";
    for (int i = 1; i <= 20000; ++i)
        text += std::to_string(i) + "\t0\n";
    text += "20001\t0\t" + std::string(600000, '\t') + "1\n";
    auto r = readAs("trc", text, "huge.trc");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Malformed);
    EXPECT_TRUE(r.error().line.has_value());
}

TEST(TrcReader, ProgressIsReportedAndCanCancel)
{
    Trial big = makeHelix(40000, 10);
    const std::string text = writeAs("trc", big);
    ASSERT_GT(text.size(), 2u << 20);
    EXPECT_TRUE(readWithProgressThenCancel("trc", text, "big.trc").ok());
}

TEST(TrcWriter, WritesOpenSimHeaderAndEmptyFieldsForMissing)
{
    Trial t = makeHelix(3, 2, 60.0);
    t.firstFrame = 5;
    t.units = "mm";
    punch(t, 1, 1, 2);
    const std::string s = writeAs("trc", t);
    // Line by line, as OpenSim's TRC reader expects.
    std::vector<std::string> lines;
    std::size_t b = 0;
    for (std::size_t e; (e = s.find('\n', b)) != std::string::npos; b = e + 1)
        lines.push_back(s.substr(b, e - b));
    ASSERT_GE(lines.size(), 9u);
    EXPECT_EQ(lines[0].rfind("PathFileType\t4\t(X/Y/Z)\t", 0), 0u) << lines[0];
    EXPECT_EQ(lines[1],
        "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames");
    EXPECT_EQ(lines[2], "60\t60\t3\t2\tmm\t60\t5\t3");
    EXPECT_EQ(lines[3], "Frame#\tTime\tM1\t\t\tM2\t\t\t");
    EXPECT_EQ(lines[4], "\t\tX1\tY1\tZ1\tX2\tY2\tZ2\t");
    EXPECT_EQ(lines[5], "");
    EXPECT_EQ(lines[6].rfind("5\t", 0), 0u);
    // Frame 6, marker 2 missing: three empty fields at the end of the row.
    EXPECT_EQ(lines[7].rfind("6\t", 0), 0u);
    EXPECT_EQ(lines[7].substr(lines[7].size() - 4), "\t\t\t\t");
    EXPECT_EQ(lines.size(), 9u);
}

TEST(TrcReader, OneNamePerFieldLoneCrLineEndsAndByteOrderMark)
{
    // Names not padded with two empty fields, classic-Mac CR line ends, a UTF-8 BOM, no X1 Y1 Z1 line.
    const std::string text = "\xEF\xBB\xBFPathFileType\t4\t(X/Y/Z)\tmac.trc\r"
                             "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\r"
                             "200\t200\t2\t3\tmm\r"
                             "Frame#\tTime\tA\tB\tC\r"
                             "1\t0\t1\t2\t3\t4\t5\t6\t7\t8\t9\r"
                             "2\t0.005\t1\t2\t3\t\t\t\t7\t8\t9\r";
    auto r = readAs("trc", text);
    ASSERT_TRUE(r.ok()) << r.error().describe();
    const Trial& t = r->trial;
    ASSERT_EQ(t.markers.size(), 3u);
    EXPECT_EQ(t.markers[2].label, "C");
    EXPECT_EQ(t.frameCount(), 2u);
    EXPECT_DOUBLE_EQ(t.frameRate, 200.0);
    EXPECT_FALSE(t.markers[1].traj.isValid(1));
    EXPECT_DOUBLE_EQ(t.markers[2].traj.x[1], 7.0);
    EXPECT_TRUE(hasWarningWith(*r, "X1 Y1 Z1"));
    EXPECT_EQ(format("trc").sniff(asBytes(text)), 100);
}

TEST(TrcReader, RateFromTimeColumnWhenHeaderHasNone)
{
    const std::string text = "PathFileType\t4\n"
                             "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n"
                             "x\tx\t3\t1\tmm\n"
                             "Frame#\tTime\tA\t\t\n"
                             "\t\tX1\tY1\tZ1\n"
                             "1\t0.000\t1\t2\t3\n2\t0.004\t1\t2\t3\n3\t0.008\t1\t2\t3\n";
    auto r = readAs("trc", text);
    ASSERT_TRUE(r.ok()) << r.error().describe();
    EXPECT_DOUBLE_EQ(r->trial.frameRate, 250.0);
    EXPECT_TRUE(hasWarningWith(*r, "Time column"));
}

namespace {

/// OpenSim's TRC reading rules (TRCFileAdapter, opensim-core): tab-delimited tokens with empty
/// tokens erased for the header lines; exactly the 8 header keys and 8 values; NumMarkers + 2 column
/// labels (Frame#, Time, names); X<k> Y<k> Z<k> labels; blank lines skipped before the data; every data
/// row has NumMarkers * 3 + 2 tokens (a trailing tab ends the last token), a missing marker has three
/// empty tokens, the data ends at the first empty line.
std::string openSimProblems(const std::string& text)
{
    std::vector<std::string> lines;
    std::size_t b = 0;
    for (std::size_t e; (e = text.find('\n', b)) != std::string::npos; b = e + 1)
        lines.push_back(text.substr(b, e - b));
    auto tokens = [](const std::string& l, bool eraseEmpty) {
        std::vector<std::string> t;
        std::size_t s = 0;
        for (;;) {
            const auto p = l.find('\t', s);
            const std::string tok = l.substr(s, p == std::string::npos ? std::string::npos : p - s);
            if (p == std::string::npos) {
                if (!tok.empty())
                    t.push_back(tok);
                break;
            }
            t.push_back(tok);
            s = p + 1;
        }
        if (eraseEmpty)
            t.erase(std::remove(t.begin(), t.end(), std::string()), t.end());
        return t;
    };
    if (lines.size() < 6)
        return "fewer than 6 lines";
    if (tokens(lines[0], true).at(0) != "PathFileType")
        return "line 1";
    const auto keys = tokens(lines[1], true);
    const std::vector<std::string> expectedKeys { "DataRate", "CameraRate", "NumFrames", "NumMarkers", "Units",
        "OrigDataRate", "OrigDataStartFrame", "OrigNumFrames" };
    if (keys != expectedKeys)
        return "header keys";
    const auto values = tokens(lines[2], true);
    if (values.size() != keys.size())
        return "header values";
    const std::size_t n = std::stoul(values[3]);
    const auto labels = tokens(lines[3], true);
    if (labels.size() != n + 2 || labels[0] != "Frame#" || labels[1] != "Time")
        return "column labels";
    const auto xyz = tokens(lines[4], true);
    for (std::size_t i = 1; i <= n; ++i)
        for (std::size_t k = 0; k < 3; ++k)
            if (xyz.at((i - 1) * 3 + k) != std::string(1, "XYZ"[k]) + std::to_string(i))
                return "xyz labels";
    std::size_t row = 5;
    while (row < lines.size() && lines[row].empty())
        ++row;
    std::size_t rows = 0;
    for (; row < lines.size() && !lines[row].empty(); ++row, ++rows) {
        const auto t = tokens(lines[row], false);
        if (t.size() != n * 3 + 2)
            return "row " + std::to_string(row + 1) + " has " + std::to_string(t.size()) + " tokens";
        for (std::size_t c = 2; c < t.size(); c += 3) {
            const bool e0 = t[c].empty(), e1 = t[c + 1].empty(), e2 = t[c + 2].empty();
            if (!(e0 && e1 && e2))
                for (std::size_t k = 0; k < 3; ++k)
                    (void)std::stod(t[c + k]);
        }
        (void)std::stod(t[1]);
    }
    if (rows != std::stoul(values[2]))
        return "NumFrames";
    return {};
}

} // namespace

TEST(TrcWriter, OutputFollowsOpenSimReadingRules)
{
    Trial t = makeHelix(50, 4, 100.0);
    t.markers[1].label = "R Knee"; // spaces are fine in OpenSim labels
    t.markers[2].label = ""; // an empty label must not shift the columns
    punch(t, 0, 0, 3);
    punch(t, 3, 10, 50);
    const std::string s = writeAs("trc", t);
    EXPECT_EQ(openSimProblems(s), "");
    // The checker is not a rubber stamp: a real OpenSim-readable file passes, a damaged one fails.
    auto real = readTrialFile(textFixture("Res16bits.trc"));
    ASSERT_TRUE(real.ok());
    EXPECT_EQ(openSimProblems(writeAs("trc", real->trial)), "");
    std::string damaged = s;
    damaged.replace(damaged.find("\tX2\t"), 4, "\tQ2\t");
    EXPECT_NE(openSimProblems(damaged), "");
    auto back = readAs("trc", s);
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(back->trial.markers[2].label, "Marker3");
    EXPECT_EQ(back->trial.markers[1].label, "R Knee");
}

namespace {

std::vector<std::string> linesOf(const std::string& s)
{
    std::vector<std::string> lines;
    std::size_t b = 0;
    for (std::size_t e; (e = s.find('\n', b)) != std::string::npos; b = e + 1)
        lines.push_back(s.substr(b, e - b));
    return lines;
}

} // namespace

TEST(TrcWriter, KeepsTheHeaderFieldsAndTheTimeColumnItRead)
{
    // A capture exported at 100 Hz from a 200 Hz camera, starting at frame 17 of the original take, with a Time
    // column that does not start at (frame - 1) / rate and a key no other writer has.
    const std::string trc = "PathFileType\t3\t(X/Y/Z)\ttake7.trc\n"
                            "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\t"
                            "OrigNumFrames\tSubject\n"
                            "100.00\t200.00\t3\t1\tmm\t200.00\t17\t9000\tP04\n"
                            "Frame#\tTime\tLASI\t\t\t\n"
                            "\t\tX1\tY1\tZ1\t\n"
                            "\n"
                            "17\t12.3456789\t1\t2\t3\t\n"
                            "18\t12.3556789\t\t\t\t\n"
                            "19\t12.3656790\t7\t8\t9\t\n";
    auto r = readAs("trc", trc);
    ASSERT_TRUE(r) << r.error().message;
    const std::vector<std::string> out = linesOf(writeAs("trc", r->trial));
    ASSERT_GE(out.size(), 9u);
    EXPECT_EQ(out[0].rfind("PathFileType\t3\t(X/Y/Z)\t", 0), 0u) << out[0];
    EXPECT_EQ(out[1],
        "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\tSubject");
    EXPECT_EQ(out[2], "100\t200.00\t3\t1\tmm\t200.00\t17\t9000\tP04");
    EXPECT_EQ(out[6].rfind("17\t12.3456789\t", 0), 0u) << out[6];
    EXPECT_EQ(out[7].rfind("18\t12.3556789\t", 0), 0u) << out[7];
    EXPECT_EQ(out[8].rfind("19\t12.365679\t", 0), 0u) << out[8];
    // Read again, it is the same trial with the same times.
    auto back = readAs("trc", writeAs("trc", r->trial));
    ASSERT_TRUE(back);
    ASSERT_TRUE(back->trial.text && r->trial.text);
    EXPECT_EQ(back->trial.text->times, r->trial.text->times);
    // Every field as read but DataRate, which is written as the trial's rate (100.00 reads back as 100).
    const auto& h1 = r->trial.text->header;
    const auto& h2 = back->trial.text->header;
    ASSERT_EQ(h2.size(), h1.size());
    EXPECT_EQ(h2.front(), (std::pair<std::string, std::string> { "DataRate", "100" }));
    EXPECT_TRUE(std::equal(h1.begin() + 1, h1.end(), h2.begin() + 1));
    // The numeric CSV writer takes the times too.
    const std::vector<std::string> csv = linesOf(writeAs("csv", r->trial));
    ASSERT_GE(csv.size(), 2u);
    EXPECT_EQ(csv[1].rfind("17,12.3456789,", 0), 0u) << csv[1];
}

TEST(TrcWriter, TimesThatNoLongerMatchTheFramesAreNotWritten)
{
    auto r = readFixture("Gait.trc");
    ASSERT_TRUE(readBy(r, "trc"));
    Trial t = r->trial;
    ASSERT_TRUE(t.text);
    ASSERT_EQ(t.text->times.size(), t.frameCount());
    EXPECT_EQ(linesOf(writeAs("trc", t))[2].substr(0, 11), "100\t100.00\t") << "CameraRate kept as written";
    // A trial whose frames changed without its times: the times follow from the rate again.
    t.text->times.pop_back();
    const std::vector<std::string> out = linesOf(writeAs("trc", t));
    EXPECT_EQ(out[6].rfind("1\t0\t", 0), 0u) << out[6];
    EXPECT_EQ(out[7].rfind("2\t0.01\t", 0), 0u) << out[7];
}
