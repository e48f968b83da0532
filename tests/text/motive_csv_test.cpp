// SPDX-License-Identifier: GPL-3.0-or-later
// OptiTrack Motive CSV: the real exports of tests/data/motive (PROVENANCE.md), rigid-body markers and their
// names, units, missing samples, refusals of exports without marker positions, damaged input, and sniffing
// of both new formats against every other committed fixture.
#include "text_test_util.h"

#include <gtest/gtest.h>

using namespace trajfill;
using namespace trajfill::test;

namespace {

std::string motiveFixture(const std::string& name)
{
    return std::string(TRAJFILL_TEST_DATA_DIR) + "/motive/" + name;
}

/// A Motive 2.x-style export (with the Parent row) in meters, written by hand from the documented layout:
/// a rigid body (rotation, position, mean marker error), its two rigid-body markers, the measured marker
/// of the same name as one of them, an unlabelled marker, a bone and a bone marker.
const std::string kMixed =
    "Format Version,1.23,Take Name,walk 01,Take Notes,,Capture Frame Rate,240.000000,Export Frame Rate,120.000000,"
    "Capture Start Time,2020-01-01 10.00.00.000 AM,Total Frames in Take,4,Total Exported Frames,4,"
    "Rotation Type,Quaternion,Length Units,Meters,Coordinate Space,Global\n"
    "\n"
    ",Type,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,"
    "Rigid Body Marker,Rigid Body Marker,Rigid Body Marker,Rigid Body Marker,Rigid Body Marker,Rigid Body Marker,"
    "Marker,Marker,Marker,Marker,Marker,Marker,Bone,Bone,Bone,Bone,Bone,Bone,Bone,Bone Marker,Bone Marker,Bone Marker\n"
    ",Name,Wand,Wand,Wand,Wand,Wand,Wand,Wand,Wand,Wand:Marker1,Wand:Marker1,Wand:Marker1,Marker2,Marker2,Marker2,"
    "Wand:Marker1,Wand:Marker1,Wand:Marker1,Unlabeled 7,Unlabeled 7,Unlabeled 7,"
    "Skel:Hip,Skel:Hip,Skel:Hip,Skel:Hip,Skel:Hip,Skel:Hip,Skel:Hip,Skel:LFHD,Skel:LFHD,Skel:LFHD\n"
    ",ID,1,1,1,1,1,1,1,1,\"1:1\",\"1:1\",\"1:1\",\"1:2\",\"1:2\",\"1:2\",\"A1\",\"A1\",\"A1\",\"B7\",\"B7\",\"B7\","
    "2,2,2,2,2,2,2,3,3,3\n"
    ",Parent,,,,,,,,,Wand,Wand,Wand,Wand,Wand,Wand,,,,,,,,,,,,,,Skel,Skel,Skel\n"
    ",,Rotation,Rotation,Rotation,Rotation,Position,Position,Position,Mean Marker Error,Position,Position,Position,"
    "Position,Position,Position,Position,Position,Position,Position,Position,Position,Rotation,Rotation,Rotation,"
    "Rotation,Position,Position,Position,Position,Position,Position\n"
    "Frame,Time (Seconds),X,Y,Z,W,X,Y,Z,,X,Y,Z,X,Y,Z,X,Y,Z,X,Y,Z,X,Y,Z,W,X,Y,Z,X,Y,Z\n"
    "5,0.041667,0,0,0,1,0.5,0.25,1,0.0001,0.5,0.3,1,0.45,0.2,1.0,0.501,0.299,1.002,-1.5,2.5,0.125,0,0,0,1,1,1,1,"
    "1.1,1.2,1.3\n"
    "6,0.05,0,0,0,1,0.5,0.25,1,0.0001,0.51,0.3,1,0.45,0.2,1.0,,,,-1.5,2.5,0.125,0,0,0,1,1,1,1,1.1,1.2,1.3\n"
    "7,0.058333,,,,,,,,,,,,,,,0.503,0.297,1.004,,,,0,0,0,1,1,1,1,1.1,1.2,1.3\n"
    "8,0.066667,0,0,0,1,0.5,0.25,1,0.0001,0.52,0.3,1,0.45,0.2,1.0,0.504,0.296,1.005\n";

} // namespace

TEST(MotiveCsv, ReadsRealMarkerExport)
{
    const std::string path = motiveFixture("test_markers_enabled_first200.csv");
    auto r = readTrialFile(path);
    ASSERT_TRUE(readBy(r, "motive-csv"));
    const Trial& t = r->trial;
    // Facts from the file (PROVENANCE.md): 18 markers "Unlabeled 1036".."Unlabeled 1053", 200 rows, frames
    // 0-199, 360 Hz, Millimeters; the last three markers empty in every row.
    ASSERT_EQ(t.markers.size(), 18u);
    for (std::size_t m = 0; m < 18; ++m)
        EXPECT_EQ(t.markers[m].label, "Unlabeled " + std::to_string(1036 + m));
    EXPECT_EQ(t.frameCount(), 200u);
    EXPECT_EQ(t.firstFrame, 0);
    EXPECT_DOUBLE_EQ(t.frameRate, 360.0);
    EXPECT_EQ(t.units, "mm");
    EXPECT_EQ(missingSamples(t), 600u);
    for (std::size_t m = 15; m < 18; ++m)
        EXPECT_EQ(t.markers[m].traj.validCount(), 0u) << m;
    // Row of frame 0: 2659.741943,-830.793884,-2862.191650 for Unlabeled 1036.
    EXPECT_DOUBLE_EQ(t.markers[0].traj.x[0], 2659.741943);
    EXPECT_DOUBLE_EQ(t.markers[0].traj.y[0], -830.793884);
    EXPECT_DOUBLE_EQ(t.markers[0].traj.z[0], -2862.191650);
    // Row of frame 1, Unlabeled 1037: 2031.055664,34.594387,724.334412.
    EXPECT_DOUBLE_EQ(t.markers[1].traj.x[1], 2031.055664);
    EXPECT_DOUBLE_EQ(t.markers[1].traj.y[1], 34.594387);
    EXPECT_DOUBLE_EQ(t.markers[1].traj.z[1], 724.334412);
    EXPECT_NE(t.source.detail.find("1.23"), std::string::npos) << t.source.detail;
}

TEST(MotiveCsv, RefusesRealExportWithoutMarkerColumns)
{
    const std::string path = motiveFixture("test_default_first20.csv");
    auto r = readTrialFile(path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Unsupported);
    EXPECT_NE(r.error().message.find(path), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("no marker positions"), std::string::npos) << r.error().message;
}

TEST(MotiveCsv, RefusesRealRigidBodyOnlyExport)
{
    // pathviewr's example: three rigid bodies, 8 columns each (4 rotation, 3 position, 1 mean marker error).
    const std::string path = motiveFixture("pathviewr_motive_example_first50.csv");
    auto r = readTrialFile(path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Unsupported);
    EXPECT_NE(r.error().message.find(path), std::string::npos);
    EXPECT_NE(r.error().message.find("no marker positions, only 24 columns"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("12 of them rotations"), std::string::npos) << r.error().message;
}

TEST(MotiveCsv, RefusesRotationsOnlyExport)
{
    const std::string s = "Format Version,1.23,Export Frame Rate,100,Length Units,Millimeters\n\n"
                          ",Type,Rigid Body,Rigid Body,Rigid Body,Rigid Body\n,Name,B,B,B,B\n,ID,1,1,1,1\n"
                          ",,Rotation,Rotation,Rotation,Rotation\nFrame,Time (Seconds),X,Y,Z,W\n0,0,0,0,0,1\n";
    auto r = readTrialBytes(asBytes(s), "rot.csv");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Unsupported);
    EXPECT_NE(r.error().message.find("rot.csv"), std::string::npos);
    EXPECT_NE(r.error().message.find("4 of them rotations"), std::string::npos) << r.error().message;
}

TEST(MotiveCsv, RigidBodyMarkersUnitsAndMissingSamples)
{
    auto r = readTrialBytes(asBytes(kMixed), "mixed.csv");
    ASSERT_TRUE(readBy(r, "motive-csv"));
    const Trial& t = r->trial;
    // The measured marker keeps its name ("Wand:Marker1"), the rigid-body marker of the same name is told apart
    // by its type, "Marker2" gets its parent's name, the bone marker is read, the rigid body's and bone's poses
    // are not.
    EXPECT_TRUE(hasLabels(
        t, { "Wand:Marker1 [Rigid Body Marker]", "Wand:Marker2", "Wand:Marker1", "Unlabeled 7", "Skel:LFHD" }));
    ASSERT_EQ(t.frameCount(), 4u);
    EXPECT_EQ(t.firstFrame, 5);
    EXPECT_DOUBLE_EQ(t.frameRate, 120.0); // Export Frame Rate, not Capture Frame Rate
    EXPECT_EQ(t.units, "mm");
    // Meters scaled to mm.
    EXPECT_DOUBLE_EQ(t.markers[0].traj.x[0], 500.0);
    EXPECT_DOUBLE_EQ(t.markers[0].traj.x[1], 510.0);
    EXPECT_DOUBLE_EQ(t.markers[2].traj.z[0], 1002.0);
    EXPECT_DOUBLE_EQ(t.markers[3].traj.x[0], -1500.0);
    EXPECT_DOUBLE_EQ(t.markers[3].traj.z[0], 125.0);
    EXPECT_DOUBLE_EQ(t.markers[4].traj.y[2], 1200.0);
    // Empty cells and cells left off the end of a row are missing.
    EXPECT_FALSE(t.markers[0].traj.valid[2]);
    EXPECT_FALSE(t.markers[2].traj.valid[1]);
    EXPECT_TRUE(t.markers[2].traj.valid[2]);
    EXPECT_FALSE(t.markers[3].traj.valid[2]);
    EXPECT_FALSE(t.markers[3].traj.valid[3]);
    EXPECT_FALSE(t.markers[4].traj.valid[3]);
    EXPECT_EQ(missingSamples(t), 6u);
    EXPECT_TRUE(hasWarningWith(*r, "15 columns of 2 rigid bodies, bones"));
}

TEST(MotiveCsv, UnitsAndRateSettings)
{
    auto make = [](const std::string& settings) {
        return "Format Version,1.21," + settings
            + "\n\n,Type,Marker,Marker,Marker\n,Name,A,A,A\n,ID,1,1,1\n,,Position,Position,Position\n"
              "Frame,Time (Seconds),X,Y,Z\n0,0,1,2,3\n1,0.02,1,2,3\n2,0.04,1,2,3\n";
    };
    struct Case
    {
        std::string settings;
        double x;
        double rate;
    };
    const Case cases[] = {
        { "Capture Frame Rate,50,Length Units,Millimeters", 1.0, 50.0 },
        { "Export Frame Rate,25,Length Units,Centimeters", 10.0, 25.0 },
        { "Export Frame Rate,25,Length Units,Inches", 25.4, 25.0 },
        { "Length Units,Meters", 1000.0, 50.0 }, // rate from the Time column
    };
    for (const auto& c : cases) {
        auto r = readTrialBytes(asBytes(make(c.settings)), "u.csv");
        ASSERT_TRUE(readBy(r, "motive-csv")) << c.settings;
        EXPECT_DOUBLE_EQ(r->trial.markers[0].traj.x[0], c.x) << c.settings;
        EXPECT_DOUBLE_EQ(r->trial.frameRate, c.rate) << c.settings;
    }
    auto bad = readTrialBytes(asBytes(make("Length Units,Furlongs")), "u.csv");
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().message.find("Furlongs"), std::string::npos);
    auto noUnits = readTrialBytes(asBytes(make("Export Frame Rate,25")), "u.csv");
    ASSERT_TRUE(noUnits.ok());
    EXPECT_DOUBLE_EQ(noUnits->trial.markers[0].traj.x[0], 1000.0);
    EXPECT_TRUE(hasWarningWith(*noUnits, "no Length Units"));
}

TEST(MotiveCsv, DamagedInputGivesClearErrors)
{
    const std::string head = "Format Version,1.23,Export Frame Rate,100,Length Units,Millimeters\n\n"
                             ",Type,Marker,Marker,Marker\n,Name,A,A,A\n,ID,1,1,1\n,,Position,Position,Position\n";
    struct Case
    {
        std::string text;
        const char* needle;
    };
    const Case cases[] = {
        { head, "ends before the Frame,Time" },
        { head + "Frame,Time (Seconds),X,Y,Z\n0,0,1,zz,3\n", "cell 4 ('zz') is not a number" },
        { head + "Frame,Time (Seconds),X,Y,Z\n0,0,1,2,3,4\n", "this row has 6 cells" },
        { head + "Frame,Time (Seconds),X,Y,Z\nfirst,0,1,2,3\n", "expected a frame number" },
        { "Format Version,1.23\n\nType,Marker\n", "expected a header row" },
        { "Format Version,3.0,Export Frame Rate,100\n", "Format Version '3.0'" },
    };
    for (const auto& c : cases) {
        auto r = format("motive-csv").read(asBytes(c.text), "bad.csv", {});
        ASSERT_FALSE(r.ok()) << c.needle;
        EXPECT_NE(r.error().message.find("bad.csv"), std::string::npos) << r.error().message;
        EXPECT_NE(r.error().message.find(c.needle), std::string::npos) << r.error().message;
    }
}

TEST(MotiveCsv, EveryTruncationReadsOrFailsCleanly)
{
    const auto bytes = fileBytes(motiveFixture("test_markers_enabled_first200.csv"));
    const std::string whole(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    for (std::size_t cut = 0; cut < whole.size(); cut += (cut < 5000 ? 7 : 1009)) {
        auto r = format("motive-csv").read(asBytes(whole.substr(0, cut)), "cut.csv", {});
        if (!r.ok()) {
            EXPECT_NE(r.error().message.find("cut.csv"), std::string::npos) << cut;
            continue;
        }
        EXPECT_LE(r->trial.frameCount(), 200u) << cut;
    }
    for (std::size_t cut = 0; cut < kMixed.size(); ++cut) {
        auto r = format("motive-csv").read(asBytes(kMixed.substr(0, cut)), "cut.csv", {});
        if (!r.ok()) {
            EXPECT_NE(r.error().message.find("cut.csv"), std::string::npos) << cut;
        }
    }
}

TEST(MotiveCsv, ProgressAndCancel)
{
    std::string s = kMixed;
    for (int i = 9; i < 40000; ++i)
        s += std::to_string(i) + ",0,0,0,0,1,0.5,0.25,1,0.0001,0.52,0.3,1,0.45,0.2,1.0,0.504,0.296,1.005\n";
    (void)readWithProgressThenCancel("motive-csv", s, "long.csv");
}

// Both new readers win their own files whatever the extension, and claim none of the other readers' files.
TEST(NewFormatSniff, QtmAndMotiveWinTheirFilesAndNoOthers)
{
    auto detected = [](const std::vector<std::byte>& bytes, const std::string& name) {
        const TrialFormat* f = builtinFormats().detect(bytes, name);
        return f ? f->id() : std::string("none");
    };
    const std::pair<std::string, const char*> own[] = {
        { std::string(TRAJFILL_TEST_DATA_DIR) + "/qtm/stand_3D.tsv", "qtm-tsv" },
        { std::string(TRAJFILL_TEST_DATA_DIR) + "/qtm/stand_6D_first40.tsv", "qtm-tsv" },
        { motiveFixture("test_markers_enabled_first200.csv"), "motive-csv" },
        { motiveFixture("test_default_first20.csv"), "motive-csv" },
        { motiveFixture("pathviewr_motive_example_first50.csv"), "motive-csv" },
    };
    for (const auto& [path, id] : own) {
        const auto bytes = fileBytes(path);
        ASSERT_FALSE(bytes.empty()) << path;
        for (const char* ext : { ".tsv", ".csv", ".txt", ".trc", ".dat" })
            EXPECT_EQ(detected(bytes, "renamed" + std::string(ext)), id) << path << " as " << ext;
    }
    const TrialFormat& qtm = format("qtm-tsv");
    const TrialFormat& motive = format("motive-csv");
    std::size_t others = 0;
    for (const char* dir : { "text", "c3d", "roles" }) {
        const std::filesystem::path root = std::filesystem::path(TRAJFILL_TEST_DATA_DIR) / dir;
        if (!std::filesystem::is_directory(root))
            continue;
        for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
            if (!e.is_regular_file() || e.path().filename() == "PROVENANCE.md")
                continue;
            const auto bytes = fileBytes(e.path().string());
            const std::span<const std::byte> head(bytes.data(), std::min<std::size_t>(bytes.size(), 1 << 16));
            EXPECT_EQ(qtm.sniff(head), 0) << e.path();
            EXPECT_EQ(motive.sniff(head), 0) << e.path();
            ++others;
        }
    }
    EXPECT_GT(others, 30u);
    // What TrajFill's own writers write is not claimed either.
    const Trial t = makeHelix(20, 3);
    for (const char* id : { "trc", "mokka", "csv" }) {
        for (const char* sep : { ",", "\t" }) {
            WriteOptions o;
            o.separator = sep;
            const std::string s = writeAs(id, t, o);
            EXPECT_EQ(qtm.sniff(asBytes(s)), 0) << id;
            EXPECT_EQ(motive.sniff(asBytes(s)), 0) << id;
        }
    }
    const std::string q = writeAs("qtm-tsv", t);
    const std::vector<std::byte> qb(asBytes(q).begin(), asBytes(q).end());
    EXPECT_EQ(detected(qb, "out.csv"), "qtm-tsv");
}

TEST(MotiveCsv, QuotedHeaderCells)
{
    // A name in quotes may hold commas; quoted IDs (as Motive writes them) are stepped over like any cell.
    const std::string s = "Format Version,1.23,Export Frame Rate,100,Length Units,Millimeters\n\n"
                          ",Type,Marker,Marker,Marker,\"Marker\",\"Marker\",\"Marker\"\n"
                          ",Name,\"Hand, left\",\"Hand, left\",\"Hand, left\", B , B , B \n"
                          ",ID,\"1,1\",\"1,1\",\"1,1\",\"2\",\"2\",\"2\"\n"
                          ",,Position,Position,Position,Position,Position,Position\n"
                          "Frame,Time (Seconds),X,Y,Z,X,Y,Z\n0,0,1,2,3,4,5,6\n";
    auto r = readTrialBytes(asBytes(s), "q.csv");
    ASSERT_TRUE(readBy(r, "motive-csv"));
    EXPECT_TRUE(hasLabels(r->trial, { "Hand, left", "B" }));
    EXPECT_DOUBLE_EQ(r->trial.markers[1].traj.z[0], 6.0);
}
