// SPDX-License-Identifier: GPL-3.0-or-later
// Issue 10: every export a text writer makes reads back equal (markers, labels, valid flags,
// coordinates, frame count and numbering): trials of no markers, labels with line ends, tabs,
// separators or control characters, first frames at or below 0 and beyond 2^32, and every trial
// file under tests/data and the shared data folder.
#include "text_test_util.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <gtest/gtest.h>
#include <iostream>
#include <limits>

namespace fs = std::filesystem;
using namespace trajfill;
using namespace trajfill::test;

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAsan = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAsan = true;
#else
constexpr bool kAsan = false;
#endif
#else
constexpr bool kAsan = false;
#endif

/// What a writer writes as a sample (valid and finite); anything else is written missing.
bool writable(const Trajectory& t, std::size_t i)
{
    return t.valid[i] && std::isfinite(t.x[i]) && std::isfinite(t.y[i]) && std::isfinite(t.z[i]);
}

/// One writer with its options, and the name the written file gets (its extension matters for
/// detection only as a tie-break).
struct Writer
{
    const char* id;
    const char* separator;
    const char* name;
};

const Writer kWriters[] = {
    { "trc", "\t", "out.trc" },
    { "mokka", ",", "out.txt" },
    { "mokka", "\t", "out.csv" },
    { "csv", ",", "out.csv" },
    { "csv", "\t", "out.txt" },
};

std::string describe(const Writer& w)
{
    return std::string(w.id) + " sep '" + (std::string(w.separator) == "\t" ? "tab" : w.separator) + "'";
}

/// Writes `src` with this writer, reads it back through format detection, and checks that what
/// comes back is what was written: the same markers and labels, frame count, first frame, rate,
/// valid flags and coordinates (exact: every writer writes exact text by default; TRC writes a
/// sample that came from a C3D float as that float's text, so it is compared as a float).
/// Returns false (with the reason in `refused`) when the writer refused the trial.
bool expectReadsBackEqual(const Trial& src, const Writer& w, const std::string& what, std::string* refused = nullptr)
{
    WriteOptions o;
    o.separator = w.separator;
    std::vector<std::byte> out;
    const auto st = format(w.id).write(src, out, o);
    if (!st) {
        EXPECT_FALSE(st.error().message.empty()) << what;
        if (refused)
            *refused = st.error().message;
        else
            ADD_FAILURE() << what << ": " << describe(w) << " refused: " << st.error().describe();
        return false;
    }
    const auto r = readTrialBytes(out, w.name);
    EXPECT_TRUE(r.ok()) << what << " -> " << describe(w) << ": " << (r.ok() ? "" : r.error().describe());
    if (!r.ok())
        return true;
    const Trial& t = r->trial;
    const std::string ctx = what + " -> " + describe(w);
    EXPECT_EQ(t.source.format, w.id) << ctx;
    EXPECT_EQ(t.markers.size(), src.markers.size()) << ctx;
    EXPECT_EQ(t.frameCount(), src.frameCount()) << ctx;
    // A CSV of no frames has no row to hold the first frame number (docs/text-formats.md).
    if (!(std::string(w.id) == "csv" && src.frameCount() == 0)) {
        EXPECT_EQ(t.firstFrame, src.firstFrame) << ctx;
    }
    // CSV has no rate field: it comes from the Time column (rounded to 0.001 Hz, or whole Hz).
    EXPECT_NEAR(t.frameRate, src.frameRate, std::string(w.id) == "csv" ? 1e-3 * src.frameRate : 0.0) << ctx;
    if (t.markers.size() != src.markers.size() || t.frameCount() != src.frameCount())
        return true;
    const bool floatText = std::string(w.id) == "trc" && src.c3d.has_value();
    for (std::size_t m = 0; m < src.markers.size(); ++m) {
        const std::string& label = src.markers[m].label;
        if (!label.empty()) { // an empty label is written as a made-up name (docs/text-formats.md)
            EXPECT_EQ(t.markers[m].label, label) << ctx << " marker " << m;
        }
        const Trajectory& a = src.markers[m].traj;
        const Trajectory& b = t.markers[m].traj;
        std::size_t bad = 0;
        std::string first;
        for (std::size_t i = 0; i < a.frameCount(); ++i) {
            const bool va = writable(a, i);
            bool same = va == (b.valid[i] != 0);
            if (same && va) {
                const double pa[3] = { a.x[i], a.y[i], a.z[i] };
                const double pb[3] = { b.x[i], b.y[i], b.z[i] };
                for (int k = 0; k < 3; ++k)
                    same =
                        same && (floatText ? static_cast<float>(pa[k]) == static_cast<float>(pb[k]) : pa[k] == pb[k]);
            }
            if (!same && bad++ == 0)
                first = "frame " + std::to_string(i) + ": valid " + std::to_string(va) + " -> "
                    + std::to_string(b.valid[i]) + " (" + std::to_string(a.x[i]) + ", " + std::to_string(a.y[i]) + ", "
                    + std::to_string(a.z[i]) + ") -> (" + std::to_string(b.x[i]) + ", " + std::to_string(b.y[i]) + ", "
                    + std::to_string(b.z[i]) + ")";
        }
        EXPECT_EQ(bad, 0u) << ctx << " marker " << m << " '" << label << "': " << bad << " samples differ, first "
                           << first;
        if (bad)
            break;
    }
    return true;
}

Trial smallTrial(std::size_t frames, const std::vector<std::string>& labels)
{
    Trial t = makeTrial(
        frames, labels,
        [](std::size_t m, std::size_t i) {
            return std::array<double, 3> { 0.1 * static_cast<double>(i) + static_cast<double>(m), -1234.5678,
                1e-3 * static_cast<double>(i * i) };
        },
        100.0);
    if (!labels.empty() && frames > 3)
        punch(t, 0, 1, 3);
    return t;
}

bool isTrialFile(const fs::path& p)
{
    std::string ext = p.extension().string();
    for (char& c : ext)
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".c3d" || ext == ".trc" || ext == ".csv" || ext == ".txt";
}

/// Every file under `root` that TrajFill reads, through every text writer. Files that do not read
/// (the broken fixtures) are skipped; a writer may refuse a trial only with a message.
void everyFileReadsBack(const fs::path& root, std::uintmax_t maxBytes, std::size_t minFiles)
{
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(root))
        if (e.is_regular_file() && isTrialFile(e.path()) && e.file_size() <= maxBytes)
            files.push_back(e.path());
    std::sort(files.begin(), files.end());
    std::size_t read = 0, written = 0, refusals = 0;
    for (const auto& p : files) {
        const auto src = readTrialFile(p.string());
        if (!src)
            continue;
        ++read;
        const std::string what = fs::relative(p, root).string();
        for (const Writer& w : kWriters) {
            std::string refused;
            if (expectReadsBackEqual(src->trial, w, what, &refused))
                ++written;
            else {
                ++refusals;
                std::cout << "  " << what << ": " << describe(w) << " refused: " << refused << "\n";
            }
        }
    }
    std::cout << root.string() << ": " << read << " of " << files.size() << " files read, " << written
              << " exports read back, " << refusals << " refused\n";
    EXPECT_GE(read, minFiles);
    EXPECT_GT(written, 0u);
}

} // namespace

TEST(TextExportReadBack, TrialWithNoMarkersKeepsItsFrames)
{
    for (std::size_t frames : { std::size_t { 0 }, std::size_t { 1 }, std::size_t { 250 } }) {
        Trial t;
        t.frameRate = 100.0;
        t.firstFrame = 7;
        t.setFrameCountHint(frames);
        for (const Writer& w : kWriters)
            expectReadsBackEqual(t, w, "no markers, " + std::to_string(frames) + " frames");
    }
}

TEST(TextExportReadBack, LabelsWithLineEndsTabsSeparatorsAndControlCharacters)
{
    const std::vector<std::string> labels = {
        "two\nlines",
        "cr\rhere",
        "tab\there",
        "comma,semi;colon",
        "back\\slash\\x41",
        std::string("nul\0bell\a", 9),
        "esc\x1b[31mred",
        " spaced ",
        "  ",
        "Time",
        "X",
        "caf\xc3\xa9 latin1 \xe9",
        "LASI_X",
        "\\",
        "del\x7f",
        "sep,,,triple",
    };
    const Trial t = smallTrial(12, labels);
    for (const Writer& w : kWriters)
        expectReadsBackEqual(t, w, "odd labels");
    for (const char* sep : { " ", "|", "::", ";" }) {
        const Writer w { "mokka", sep, "out.txt" };
        expectReadsBackEqual(t, w, "odd labels");
    }
}

TEST(TextExportReadBack, AnalogLabelsAndUnitsWithLineEndsAndSeparators)
{
    // Analog labels come from the C3D's ANALOG:LABELS; in a damaged file they can hold any byte (the
    // read-fill-write fuzz target found a line break in one, which cut Mokka's analog header).
    Trial t = smallTrial(12, { "A", "B" });
    t.analog.rate = 2.0 * t.frameRate;
    t.analog.samplesPerFrame = 2;
    t.analog.labels = { "Fx\n1", "Raw,Pin 2", "tab\there" };
    t.analog.units = { "N", "V;x", "\x01" };
    t.analog.channels.assign(3, std::vector<float>(24));
    for (std::size_t c = 0; c < 3; ++c)
        for (std::size_t k = 0; k < 24; ++k)
            t.analog.channels[c][k] = static_cast<float>(c) + 0.25f * static_cast<float>(k);
    for (const char* sep : { ",", "\t", ";" }) {
        WriteOptions o;
        o.separator = sep;
        std::vector<std::byte> out;
        ASSERT_TRUE(format("mokka").write(t, out, o).ok()) << sep;
        const auto r = readTrialBytes(out, "analog.txt");
        ASSERT_TRUE(r.ok()) << sep << ": " << r.error().describe();
        EXPECT_EQ(r->trial.analog.labels, t.analog.labels) << sep;
        EXPECT_EQ(r->trial.analog.units, t.analog.units) << sep;
        ASSERT_EQ(r->trial.analog.channels.size(), 3u) << sep;
        EXPECT_EQ(r->trial.analog.channels[2], t.analog.channels[2]) << sep;
    }
}

TEST(TextExportReadBack, FirstFramesAtOrBelowZeroAndBeyond32Bits)
{
    for (std::int64_t first : { std::int64_t { -5 }, std::int64_t { 0 }, std::int64_t { 1 }, std::int64_t { -100 },
             std::int64_t { 5'000'000'000 }, std::int64_t { -5'000'000'000 }, std::int64_t { 4'294'967'295 } }) {
        Trial t = smallTrial(100, { "A", "B" });
        t.firstFrame = first;
        for (const Writer& w : kWriters)
            expectReadsBackEqual(t, w, "first frame " + std::to_string(first));
    }
}

TEST(TextExportReadBack, MokkaFileWhoseTimeStartsAtMinusOneSecondKeepsEveryFrame)
{
    // The file: Mokka text with no header, 300 rows at 100 Hz, times from -1 s.
    std::string s = "Time,M1,,\ns,mm,mm,mm\n,X,Y,Z\n";
    for (int i = 0; i < 300; ++i)
        s += std::to_string(-1.0 + 0.01 * i) + "," + std::to_string(i) + ",2,3\n";
    auto r = readAs("mokka", s);
    ASSERT_TRUE(r.ok()) << r.error().describe();
    ASSERT_EQ(r->trial.frameCount(), 300u);
    EXPECT_EQ(r->trial.firstFrame, -99); // time -1 s at 100 Hz is frame -99 (frame 1 is at 0 s)
    for (const Writer& w : kWriters)
        expectReadsBackEqual(r->trial, w, "Mokka from -1 s");
}

TEST(TextExportReadBack, FrameNumbersTooLargeToReadBackAreRefusedWithAMessage)
{
    for (std::int64_t first : { std::int64_t { 1 } << 60, -(std::int64_t { 1 } << 60),
             std::numeric_limits<std::int64_t>::max(), std::int64_t { 1'000'000'000'000'000 } }) {
        Trial t = smallTrial(10, { "A" });
        t.firstFrame = first;
        for (const Writer& w : kWriters) {
            WriteOptions o;
            o.separator = w.separator;
            std::vector<std::byte> out;
            const auto st = format(w.id).write(t, out, o);
            ASSERT_FALSE(st.ok()) << describe(w) << " first frame " << first;
            EXPECT_NE(st.error().message.find("frame numbers"), std::string::npos) << st.error().message;
            EXPECT_NE(st.error().message.find(std::to_string(first)), std::string::npos) << st.error().message;
        }
    }
}

TEST(TextExportReadBack, EveryFileInTestData)
{
    everyFileReadsBack(TRAJFILL_TEST_DATA_DIR, std::numeric_limits<std::uintmax_t>::max(), 20);
}

// The reproduction: the bundled PiG walk (more than 150 markers with its model outputs), saved
// to .csv and .txt (Mokka text) and read back from disk.
TEST(TextExportReadBack, BundledSamplesThroughFilesOnDisk)
{
    everyFileReadsBack(TRAJFILL_SAMPLES_DIR, std::numeric_limits<std::uintmax_t>::max(), 3);
    auto src = readTrialFile(std::string(TRAJFILL_SAMPLES_DIR) + "/PiG_Motion-FlatFoot-Hole.c3d");
    ASSERT_TRUE(src.ok()) << src.error().describe();
    ASSERT_GT(src->trial.markers.size(), 150u);
    for (const char* name : { "pig.csv", "pig.txt", "pig.trc" }) {
        const std::string path = ::testing::TempDir() + "/trajfill-readback-" + name;
        ASSERT_TRUE(writeTrialFile(src->trial, path).ok()) << path;
        auto r = readTrialFile(path);
        ASSERT_TRUE(r.ok()) << name << ": " << r.error().describe();
        EXPECT_EQ(r->trial.markers.size(), src->trial.markers.size()) << name;
        EXPECT_EQ(r->trial.frameCount(), src->trial.frameCount()) << name;
        std::remove(path.c_str());
    }
}

TEST(TextExportReadBack, EveryFileInSharedData)
{
    if (!haveShared())
        GTEST_SKIP() << "shared data not present at " << TRAJFILL_SHARED_DATA_DIR;
    // Under AddressSanitizer the large C3D files take minutes: there only files up to 2 MB.
    everyFileReadsBack(TRAJFILL_SHARED_DATA_DIR,
        kAsan ? (std::uintmax_t { 2 } << 20) : std::numeric_limits<std::uintmax_t>::max(), 20);
}
