// SPDX-License-Identifier: GPL-3.0-or-later
// Format detection: each text reader must win on its own files, with and without a matching extension.
#include "text_test_util.h"

#include <gtest/gtest.h>

using namespace trajfill;
using namespace trajfill::test;

namespace {

std::string detected(const std::vector<std::byte>& bytes, const std::string& name)
{
    const TrialFormat* f = builtinFormats().detect(bytes, name);
    return f ? f->id() : std::string("none");
}

struct Case
{
    const char* file;
    const char* format;
};

} // namespace

TEST(TextSniff, EachCommittedFixtureGoesToItsReader)
{
    const Case cases[] = {
        { "Res16bits.trc", "trc" },
        { "Gait.trc", "trc" },
        { "trc_space_crlf.trc", "trc" },
        { "trc_header_disagree.trc", "trc" },
        { "mokka_comma.txt", "mokka" },
        { "mokka_semicolon_noheader.txt", "mokka" },
        { "mokka_tab_analog.txt", "mokka" },
        { "mokka_other_separator.txt", "mokka" },
        { "nexus2_devices.csv", "nexus-csv" },
        { "gait-raw.csv", "csv" },
        { "csv_header_semicolon.csv", "csv" },
        { "csv_spaces_nan.txt", "csv" },
    };
    for (const auto& c : cases) {
        const auto bytes = fileBytes(textFixture(c.file));
        ASSERT_FALSE(bytes.empty()) << c.file;
        EXPECT_EQ(detected(bytes, c.file), c.format) << c.file;
        // Content alone decides, whatever the extension says.
        for (const char* ext : { ".txt", ".csv", ".trc", ".dat" })
            EXPECT_EQ(detected(bytes, std::string("renamed") + ext), c.format) << c.file << " as " << ext;
    }
}

TEST(TextSniff, SharedRealFilesGoToTheirReaders)
{
    if (!haveShared())
        GTEST_SKIP() << "shared data not present at " << TRAJFILL_SHARED_DATA_DIR;
    const Case cases[] = {
        { "opensim-trc/leg39_swing.trc", "trc" },
        { "opensim-trc/motion_capture_walk.trc", "trc" },
        { "btkdata/TRC/Knee.trc", "trc" },
        { "btkdata/TRC/MOTEK/T.trc", "trc" },
        { "pycgm-sampledata/Sample_Static.csv", "nexus-csv" },
        { "mogapfill/gait-raw.csv", "csv" },
    };
    for (const auto& c : cases) {
        const auto bytes = fileBytes(sharedData(c.file));
        EXPECT_EQ(detected(bytes, c.file), c.format) << c.file;
    }
}

TEST(TextSniff, WrittenFilesGoBackToTheirReaders)
{
    Trial t = makeHelix(30, 3);
    for (const char* id : { "trc", "mokka", "csv" }) {
        for (const char* sep : { ",", ";", "\t" }) {
            WriteOptions o;
            o.separator = sep;
            const std::string s = writeAs(id, t, o);
            std::vector<std::byte> bytes(
                reinterpret_cast<const std::byte*>(s.data()), reinterpret_cast<const std::byte*>(s.data()) + s.size());
            EXPECT_EQ(detected(bytes, "out.csv"), id) << id << " sep '" << sep << "'";
            EXPECT_EQ(detected(bytes, "out.txt"), id) << id << " sep '" << sep << "'";
        }
    }
}

TEST(TextSniff, ScoresStayInRange)
{
    for (const auto& f : builtinFormats().formats()) {
        EXPECT_EQ(f->sniff({}), 0) << f->id();
        const std::string junk = "\x01\x02\x03 not a motion file at all \xff\xfe";
        const int s = f->sniff(asBytes(junk));
        EXPECT_GE(s, 0) << f->id();
        EXPECT_LE(s, 100) << f->id();
    }
}

// Issue 10: a trial of more than ~150 markers has header lines longer than 4 KiB; detection used
// to see only the first 4 KiB, cut inside the marker-names line, and TrajFill could not read its
// own export.
TEST(TextSniff, WideWrittenFilesGoBackToTheirReaders)
{
    for (std::size_t markers : { std::size_t { 160 }, std::size_t { 400 }, std::size_t { 3000 } }) {
        std::vector<std::string> labels;
        for (std::size_t m = 0; m < markers; ++m)
            labels.push_back("Subject01:LongMarkerName" + std::to_string(m));
        const Trial t = makeTrial(
            5, labels,
            [](std::size_t m, std::size_t i) {
                return std::array<double, 3> { 1000.25 + static_cast<double>(m), -2.5 * static_cast<double>(i), 3.0 };
            },
            100.0);
        for (const char* id : { "trc", "mokka", "csv" }) {
            for (const char* sep : { ",", "\t" }) {
                WriteOptions o;
                o.separator = sep;
                const std::string s = writeAs(id, t, o);
                ASSERT_GT(s.size(), 3 * 4096u) << id;
                EXPECT_EQ(detected(std::vector<std::byte>(asBytes(s).begin(), asBytes(s).end()), "out.csv"), id)
                    << id << " sep '" << sep << "' " << markers << " markers";
                const auto r = readTrialBytes(asBytes(s), "out.csv");
                ASSERT_TRUE(r.ok()) << id << " " << markers << ": " << r.error().describe();
                EXPECT_EQ(r->trial.source.format, id);
                EXPECT_EQ(r->trial.markers.size(), markers) << id;
            }
        }
    }
}
