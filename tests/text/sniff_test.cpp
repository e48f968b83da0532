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
