// SPDX-License-Identifier: GPL-3.0-or-later
// C3D writer: round trips of real files (samples, analog, events, parameters), filled and missing
// samples, fill provenance, trials from other formats, > 255 markers and > 65535 frames.
#include "c3d_test_helpers.h"

#include <trajfill/io/formats.h>
#include <trajfill/model/compare.h>

#include <cstring>
#include <filesystem>
#include <gtest/gtest.h>
#include <set>
#include <trial_builders.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace trajfill;
using namespace trajfill::test;

namespace {

const fs::path kDir = fs::path(TRAJFILL_TEST_DATA_DIR) / "c3d";

const TrialFormat& c3d()
{
    return *builtinFormats().find("c3d");
}

Trial readFile(const std::string& name)
{
    auto r = readTrialFile((kDir / name).string());
    EXPECT_TRUE(r.ok()) << name << ": " << (r ? "" : r.error().describe());
    return r ? std::move(r->trial) : Trial {};
}

std::vector<std::byte> writeOk(const Trial& t)
{
    std::vector<std::byte> out;
    const auto st = c3d().write(t, out, {});
    EXPECT_TRUE(st.ok()) << (st ? "" : st.error().describe());
    return out;
}

ReadOutcome readBack(const std::vector<std::byte>& bytes)
{
    auto r = c3d().read(bytes, "written.c3d", {});
    EXPECT_TRUE(r.ok()) << (r ? "" : r.error().describe());
    return r ? std::move(r.value()) : ReadOutcome {};
}

float floatAt(const std::vector<std::byte>& b, std::size_t at)
{
    float f;
    std::memcpy(&f, b.data() + at, 4);
    return f;
}

std::uint16_t wordAt(const std::vector<std::byte>& b, std::size_t at)
{
    return static_cast<std::uint16_t>(static_cast<unsigned>(b[at]) | (static_cast<unsigned>(b[at + 1]) << 8));
}

const C3dMeta::Item* param(const Trial& t, const std::string& group, const std::string& name)
{
    return findItem(*t.c3d, group, name);
}

} // namespace

class C3dRoundTrip : public ::testing::TestWithParam<std::string>
{
};

TEST_P(C3dRoundTrip, ReadsBackAsTheSameTrial)
{
    const Trial t = readFile(GetParam());
    ASSERT_TRUE(t.c3d.has_value());
    Trial back;
    roundTrip(t, GetParam(), &back);
    // Output is Intel float whatever the source.
    ASSERT_TRUE(back.c3d.has_value());
    EXPECT_EQ(back.c3d->processor, C3dMeta::Processor::Intel);
    EXPECT_TRUE(back.c3d->floatStorage);
    EXPECT_EQ(back.source.detail, "Intel float");
    EXPECT_EQ(back.events.size(), t.events.size());
    const auto bytes = writeOk(t);
    ASSERT_GT(bytes.size(), 1024u);
    EXPECT_EQ(static_cast<unsigned>(bytes[1]), 0x50u);
    EXPECT_EQ(static_cast<unsigned>(bytes[512 + 3]), 84u) << "processor byte of the parameter section";
    EXPECT_EQ(bytes.size() % 512, 0u);
    // Written twice: the same bytes (a stable writer).
    EXPECT_TRUE(writeOk(t) == writeOk(back)) << "writing the re-read trial gives other bytes";
}

INSTANTIATE_TEST_SUITE_P(RealFiles, C3dRoundTrip,
    ::testing::Values("Eb015pi.c3d", "Eb015pr.c3d", "Eb015si.c3d", "Eb015sr.c3d", "Eb015vi.c3d", "Eb015vr.c3d",
        "pc_int.c3d", "sgi_real.c3d", "dec_int.c3d", "gait-raw.c3d", "bad_parameter_section.c3d", "kyowadengyo.c3d",
        "Dance.c3d", "emgwl.c3d", "16_07.c3d"),
    FileParamName());

TEST(C3dWriter, BundledSampleKeepsEventsAndAnalogBitForBit)
{
    // resources/samples PROVENANCE: PiG walk, Intel float, 193 points, 320 frames from 143, 100 Hz,
    // 38 analog channels at 1000 Hz, 10 gait events (EVENT group).
    auto r = readTrialFile(std::string(TRAJFILL_SAMPLES_DIR) + "/PiG_Motion-FlatFoot-Hole.c3d");
    ASSERT_TRUE(r.ok()) << r.error().describe();
    const Trial& t = r->trial;
    EXPECT_EQ(t.markers.size(), 193u);
    EXPECT_EQ(t.frameCount(), 320u);
    EXPECT_EQ(t.firstFrame, 143);
    EXPECT_EQ(t.analog.channelCount(), 38u);
    EXPECT_DOUBLE_EQ(t.analog.rate, 1000.0);
    ASSERT_EQ(t.events.size(), 10u);
    EXPECT_FALSE(t.events[0].context.empty());
    Trial back;
    roundTrip(t, "PiG_Motion-FlatFoot-Hole", &back);
    ASSERT_EQ(back.events.size(), 10u);
    for (std::size_t i = 0; i < 10; ++i) {
        EXPECT_EQ(back.events[i].label, t.events[i].label);
        EXPECT_EQ(back.events[i].context, t.events[i].context);
        EXPECT_EQ(back.events[i].subject, t.events[i].subject);
        EXPECT_DOUBLE_EQ(back.events[i].time, t.events[i].time);
    }
    EXPECT_TRUE(back.c3d->analogRaw == t.c3d->analogRaw);
}

TEST(C3dWriter, FilledSamplesAreValidAndMissingOnesAreResidualMinusOne)
{
    Trial t = readFile("gait-raw.c3d");
    const int lasi = t.findMarker("LASI");
    ASSERT_GE(lasi, 0);
    auto& tr = t.markers[static_cast<std::size_t>(lasi)].traj;
    std::int64_t gapBegin = -1;
    for (std::size_t f = 0; f < tr.frameCount(); ++f)
        if (!tr.valid[f]) {
            gapBegin = static_cast<std::int64_t>(f);
            break;
        }
    ASSERT_GE(gapBegin, 0);
    tr.set(gapBegin, 1.5, 2.5, 3.5); // a filled sample
    const int lank = t.findMarker("LANK");
    auto& tk = t.markers[static_cast<std::size_t>(lank)].traj;
    tk.clear(0); // a sample made missing
    const auto bytes = writeOk(t);
    const auto o = readBack(bytes);
    const auto& b = o.trial.markers[static_cast<std::size_t>(lasi)].traj;
    EXPECT_TRUE(b.isValid(gapBegin));
    EXPECT_FLOAT_EQ(static_cast<float>(b.x[static_cast<std::size_t>(gapBegin)]), 1.5f);
    EXPECT_FLOAT_EQ(static_cast<float>(b.z[static_cast<std::size_t>(gapBegin)]), 3.5f);
    EXPECT_FALSE(o.trial.markers[static_cast<std::size_t>(lank)].traj.isValid(0));
    // The raw words of the missing sample: 0, 0, 0, -1.
    const std::size_t dataStart = (wordAt(bytes, 16) - 1u) * 512u;
    const std::size_t frameBytes = (o.trial.markers.size() * 4 + o.trial.analog.channelCount() * 16) * 4;
    (void)frameBytes;
    const std::size_t at = dataStart + static_cast<std::size_t>(lank) * 16;
    EXPECT_EQ(floatAt(bytes, at), 0.0f);
    EXPECT_EQ(floatAt(bytes, at + 4), 0.0f);
    EXPECT_EQ(floatAt(bytes, at + 8), 0.0f);
    EXPECT_EQ(floatAt(bytes, at + 12), -1.0f);
    // Data start in the header and in POINT:DATA_START agree.
    const auto* ds = param(o.trial, "POINT", "DATA_START");
    ASSERT_NE(ds, nullptr);
    EXPECT_EQ(intelU16(ds), wordAt(bytes, 16));
}

TEST(C3dWriter, FillProvenanceRoundTrips)
{
    Trial t = readFile("pc_real.c3d");
    ASSERT_GE(t.markers.size(), 2u);
    FillRecord a;
    a.marker = t.markers[0].label;
    a.range = { 10, 20 };
    a.method = "cubic-spline";
    a.params = { { "context", "10" }, { "odd;key", "a=b%c" } };
    a.note = "auto chose cubic-spline (0.41 mm)";
    FillRecord b;
    b.marker = t.markers[1].label;
    b.range = { 0, 1 };
    b.method = "linear";
    t.fills = { a, b };
    const auto o = readBack(writeOk(t));
    ASSERT_EQ(o.trial.fills.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
        EXPECT_EQ(o.trial.fills[i].marker, t.fills[i].marker);
        EXPECT_EQ(o.trial.fills[i].range, t.fills[i].range);
        EXPECT_EQ(o.trial.fills[i].method, t.fills[i].method);
        EXPECT_EQ(o.trial.fills[i].params, t.fills[i].params);
        EXPECT_EQ(o.trial.fills[i].note, t.fills[i].note);
    }
    // Frames are stored in the file's numbering (first frame 1 here): 11-20.
    const auto* ranges = param(o.trial, "TRAJFILL", "RANGES");
    ASSERT_NE(ranges, nullptr);
    EXPECT_EQ(std::string(ranges->data.begin(), ranges->data.begin() + 5), "11-20");
    // Written again with no fills: the group goes away.
    Trial again = o.trial;
    again.fills.clear();
    const auto o2 = readBack(writeOk(again));
    EXPECT_TRUE(o2.trial.fills.empty());
    EXPECT_EQ(param(o2.trial, "TRAJFILL", "RANGES"), nullptr);
}

TEST(C3dWriter, TrialFromAnotherFormatBecomesAValidC3d)
{
    Trial t = makeHelix(120, 3, 200.0);
    t.firstFrame = 7;
    t.units = "m";
    punch(t, 1, 30, 40);
    t.events.push_back({ "Foot Strike", "Left", "S1", 0.25, "" });
    t.events.push_back({ "Foot Off", "Right", "S1", 71.5, "" }); // more than a minute
    t.analog.rate = 400.0;
    t.analog.samplesPerFrame = 2;
    t.analog.labels = { "EMG1", "Fz" };
    t.analog.units = { "V", "N" };
    t.analog.channels.assign(2, std::vector<float>(240));
    for (std::size_t s = 0; s < 240; ++s) {
        t.analog.channels[0][s] = static_cast<float>(s) * 0.001f;
        t.analog.channels[1][s] = -static_cast<float>(s);
    }
    t.source.format = "trc";
    const auto bytes = writeOk(t);
    EXPECT_GE(c3d().sniff(bytes), 90);
    const auto o = readBack(bytes);
    const Trial& b = o.trial;
    EXPECT_TRUE(o.warnings.empty()) << o.warnings.front();
    ASSERT_EQ(b.markers.size(), 3u);
    EXPECT_EQ(b.markers[1].label, "M2");
    EXPECT_EQ(b.frameCount(), 120u);
    EXPECT_EQ(b.firstFrame, 7);
    EXPECT_DOUBLE_EQ(b.frameRate, 200.0);
    EXPECT_EQ(b.units, "m");
    EXPECT_EQ(b.markers[1].traj.validCount(), 110u);
    for (std::size_t f = 0; f < 120; ++f)
        if (b.markers[0].traj.valid[f]) {
            EXPECT_NEAR(b.markers[0].traj.x[f], t.markers[0].traj.x[f], 1e-4);
        }
    ASSERT_EQ(b.events.size(), 2u);
    EXPECT_EQ(b.events[0].label, "Foot Strike");
    EXPECT_EQ(b.events[0].context, "Left");
    EXPECT_EQ(b.events[0].subject, "S1");
    EXPECT_NEAR(b.events[1].time, 71.5, 1e-5);
    ASSERT_EQ(b.analog.channelCount(), 2u);
    EXPECT_EQ(b.analog.labels[1], "Fz");
    EXPECT_EQ(b.analog.units[0], "V");
    EXPECT_DOUBLE_EQ(b.analog.rate, 400.0);
    EXPECT_EQ(b.analog.channels[0], t.analog.channels[0]);
    EXPECT_EQ(b.analog.channels[1], t.analog.channels[1]);
    for (const char* g : { "POINT", "ANALOG", "TRIAL", "EVENT" })
        EXPECT_NE(findGroupIdForTest(*b.c3d, g), 0) << g;
}

// A damaged file can hold a group with id -128 (read as 128) and no POINT group at all: the writer's own
// POINT group must take a free id, not the 127 the out-of-range group is written with (found by fuzz_roundtrip:
// the written file read back with the POINT group twice and the wrong point count).
TEST(C3dWriter, GroupIdsFromADamagedFileNeverCollideWithTheWritersGroups)
{
    Trial t = makeHelix(40, 3);
    t.c3d.emplace();
    C3dMeta::Item odd;
    odd.isGroup = true;
    odd.groupId = 128;
    odd.name = "ODD";
    C3dMeta::Item vendor = odd;
    vendor.groupId = 1;
    vendor.name = "VENDOR";
    C3dMeta::Item gain;
    gain.groupId = 1;
    gain.name = "GAIN";
    gain.type = 2;
    gain.data = { std::uint8_t { 7 }, std::uint8_t { 0 } };
    t.c3d->items = { odd, vendor, gain };
    const auto o = readBack(writeOk(t));
    for (const auto& w : o.warnings)
        ADD_FAILURE() << w;
    ASSERT_EQ(o.trial.markers.size(), 3u);
    EXPECT_EQ(o.trial.frameCount(), 40u);
    std::set<int> ids;
    for (const auto& it : o.trial.c3d->items)
        if (it.isGroup) {
            EXPECT_TRUE(ids.insert(it.groupId).second) << it.name << " shares id " << it.groupId;
        }
    EXPECT_NE(findGroupIdForTest(*o.trial.c3d, "ODD"), 0);
    EXPECT_EQ(intelU16(param(o.trial, "VENDOR", "GAIN")), 7u);
}

// With every one of the 127 ids taken by the source file's groups, the writer makes room for POINT.
TEST(C3dWriter, AllGroupIdsTakenStillWritesThePoints)
{
    Trial t = makeHelix(30, 2);
    t.c3d.emplace();
    for (int id = 1; id <= 127; ++id) {
        C3dMeta::Item g;
        g.isGroup = true;
        g.groupId = id;
        g.name = "G" + std::to_string(id);
        t.c3d->items.push_back(g);
    }
    const auto o = readBack(writeOk(t));
    for (const auto& w : o.warnings)
        ADD_FAILURE() << w;
    ASSERT_EQ(o.trial.markers.size(), 2u);
    EXPECT_EQ(o.trial.frameCount(), 30u);
    EXPECT_NE(findGroupIdForTest(*o.trial.c3d, "POINT"), 0);
    EXPECT_NE(findGroupIdForTest(*o.trial.c3d, "G1"), 0);
}

TEST(C3dWriter, MoreThan255MarkersWriteLabels2)
{
    Trial t = makeHelix(20, 300);
    const auto o = readBack(writeOk(t));
    ASSERT_EQ(o.trial.markers.size(), 300u);
    EXPECT_EQ(o.trial.markers[299].label, "M300");
    EXPECT_EQ(o.trial.markers[255].label, "M256");
    ASSERT_NE(param(o.trial, "POINT", "LABELS2"), nullptr);
    EXPECT_EQ(param(o.trial, "POINT", "LABELS")->dims.at(1), 255);
}

TEST(C3dWriter, MoreThan65535FramesWriteActualFields)
{
    Trial t = makeHelix(70000, 2, 1000.0);
    t.firstFrame = 100;
    FillRecord r;
    r.marker = "M1";
    r.range = { 65000, 69990 }; // file frames 65100-70089, beyond 16 bits
    r.method = "linear";
    t.fills = { r };
    const auto bytes = writeOk(t);
    EXPECT_EQ(wordAt(bytes, 8), 65535); // header last frame saturates
    const auto o = readBack(bytes);
    EXPECT_EQ(o.trial.frameCount(), 70000u);
    EXPECT_EQ(o.trial.firstFrame, 100);
    const auto* end = param(o.trial, "TRIAL", "ACTUAL_END_FIELD");
    ASSERT_NE(end, nullptr);
    const auto lo = static_cast<unsigned>(end->data[0] | (end->data[1] << 8));
    const auto hi = static_cast<unsigned>(end->data[2] | (end->data[3] << 8));
    EXPECT_EQ(lo + 65536u * hi, 70099u);
    ASSERT_EQ(o.trial.fills.size(), 1u);
    EXPECT_EQ(o.trial.fills[0].range, r.range);
    EXPECT_NEAR(o.trial.markers[1].traj.z[69999], t.markers[1].traj.z[69999], 1e-3);
}

TEST(C3dWriter, RenamedMarkerAndTrimmedTrial)
{
    Trial t = readFile("Eb015pr.c3d");
    t.markers[2].label = "RENAMED";
    // Drop the last 50 frames: analog is re-encoded from the decoded values.
    const std::size_t n = t.frameCount() - 50;
    keepFirstFrames(t, n);
    const auto o = readBack(writeOk(t));
    EXPECT_EQ(o.trial.markers[2].label, "RENAMED");
    EXPECT_EQ(o.trial.markers[3].label, t.markers[3].label);
    EXPECT_EQ(o.trial.frameCount(), n);
    ASSERT_EQ(o.trial.analog.channelCount(), t.analog.channelCount());
    for (std::size_t c = 0; c < t.analog.channelCount(); ++c)
        EXPECT_EQ(o.trial.analog.channels[c], t.analog.channels[c]) << c;
}

TEST(C3dWriter, BlankAndDuplicateLabelsSurviveWithWarnings)
{
    Trial t = makeHelix(10, 3);
    t.markers[0].label = "Subject:LANK";
    t.markers[1].label = "Subject:LANK";
    t.markers[2].label = "";
    const auto o = readBack(writeOk(t));
    ASSERT_EQ(o.trial.markers.size(), 3u);
    EXPECT_EQ(o.trial.markers[0].label, "Subject:LANK");
    EXPECT_EQ(o.trial.markers[2].label, "");
    bool dup = false, blank = false;
    for (const auto& w : o.warnings) {
        dup = dup || w.find("appears 2 times") != std::string::npos;
        blank = blank || w.find("blank") != std::string::npos;
    }
    EXPECT_TRUE(dup);
    EXPECT_TRUE(blank);
}

TEST(C3dWriter, WritesThroughTheAtomicFileWriter)
{
    const Trial t = readFile("sgi_int.c3d");
    const fs::path out = fs::temp_directory_path() / ("trajfill-c3d-writer-" + std::to_string(::getpid()) + ".c3d");
    ASSERT_TRUE(writeTrialFile(t, out.string()).ok());
    auto r = readTrialFile(out.string());
    fs::remove(out);
    ASSERT_TRUE(r.ok()) << r.error().describe();
    EXPECT_EQ(r->trial.markers.size(), t.markers.size());
    EXPECT_EQ(r->trial.source.detail, "Intel float");
}

TEST(C3dWriter, CancelledWrite)
{
    const Trial t = makeHelix(20000, 4);
    WriteOptions o;
    o.progress = [](double) { return false; };
    std::vector<std::byte> out;
    const auto st = c3d().write(t, out, o);
    ASSERT_FALSE(st.ok());
    EXPECT_EQ(st.error().code, ErrorCode::Cancelled);
}

TEST(C3dWriter, TrimmedInt16FileReencodesAnalog)
{
    Trial t = readFile("Eb015vi.c3d"); // DEC int16, 16 analog channels, 4 samples per frame
    const std::size_t n = 100;
    keepFirstFrames(t, n);
    const auto o = readBack(writeOk(t));
    EXPECT_EQ(o.trial.frameCount(), n);
    ASSERT_EQ(o.trial.analog.channelCount(), 16u);
    for (std::size_t c = 0; c < 16; ++c)
        EXPECT_EQ(o.trial.analog.channels[c], t.analog.channels[c]) << c;
    EXPECT_EQ(o.trial.analog.labels, t.analog.labels);
    EXPECT_DOUBLE_EQ(o.trial.analog.rate, t.analog.rate);
}

TEST(C3dWriter, TrialWithNoFramesWritesAndReadsCleanly)
{
    const Trial t = makeHelix(0, 2);
    const auto o = readBack(writeOk(t));
    EXPECT_EQ(o.trial.markers.size(), 2u);
    EXPECT_EQ(o.trial.frameCount(), 0u);
    for (const auto& w : o.warnings)
        EXPECT_EQ(w.find("frames"), std::string::npos) << w;
}

TEST(C3dWriter, PointFramesStoredAsFloatIsKeptAndRead)
{
    // Some writers store POINT:FRAMES as a float; it must read (and stay a float on write).
    Trial t = readFile("pc_real.c3d");
    auto* frames = const_cast<C3dMeta::Item*>(findItem(*t.c3d, "POINT", "FRAMES"));
    ASSERT_NE(frames, nullptr);
    frames->type = 4;
    frames->dims.clear();
    frames->data.resize(4);
    const float n = 89.0f;
    std::memcpy(frames->data.data(), &n, 4);
    auto bytes = writeOk(t);
    bytes[8] = std::byte { 0xFF }; // and a header that is no help: last frame 65535
    bytes[9] = std::byte { 0xFF };
    const auto o = readBack(bytes);
    EXPECT_EQ(o.trial.frameCount(), 89u);
    EXPECT_TRUE(o.warnings.empty()) << o.warnings.front(); // a saturated header is no disagreement
    const auto* back = param(o.trial, "POINT", "FRAMES");
    ASSERT_NE(back, nullptr);
    EXPECT_EQ(back->type, 4);
}

TEST(C3dWriter, StreamsALongTrialInBlocksIdenticalToTheWholeFile)
{
    // 60,000 frames of 30 markers: about 29 MB, so several blocks of frames.
    const Trial t = makeHelix(60000, 30);
    std::vector<std::byte> whole;
    ASSERT_TRUE(c3d().write(t, whole, {}).ok());
    std::vector<std::byte> streamed;
    std::size_t pieces = 0, largest = 0;
    const auto st = c3d().writeTo(t,
        [&](std::span<const std::byte> piece) -> Status {
            ++pieces;
            largest = std::max(largest, piece.size());
            streamed.insert(streamed.end(), piece.begin(), piece.end());
            return Ok {};
        },
        {});
    ASSERT_TRUE(st.ok()) << st.error().describe();
    EXPECT_EQ(streamed, whole);
    EXPECT_GE(pieces, 5u);
    EXPECT_LE(largest, std::size_t { 9 } << 20); // never the whole file at once
    // A sink that fails stops the write with its error.
    std::size_t calls = 0;
    const auto failed = c3d().writeTo(t,
        [&](std::span<const std::byte>) -> Status {
            return ++calls < 3 ? Status { Ok {} } : Status { makeError(ErrorCode::Io, "disk full") };
        },
        {});
    ASSERT_FALSE(failed.ok());
    EXPECT_EQ(failed.error().message, "disk full");
    EXPECT_EQ(calls, 3u);
}

TEST(C3dReader, HandsBackTheFramesItHasDecodedSoAMappedFileCanDropThem)
{
    const Trial t = makeHelix(60000, 30); // about 29 MB of frames
    std::vector<std::byte> bytes;
    ASSERT_TRUE(c3d().write(t, bytes, {}).ok());
    const auto plain = readTrialBytes(bytes, "helix.c3d");
    ASSERT_TRUE(plain.ok());
    std::vector<std::pair<std::size_t, std::size_t>> done;
    ReadOptions o;
    o.inputDone = [&](std::size_t offset, std::size_t length) { done.emplace_back(offset, length); };
    const auto r = readTrialBytes(bytes, "helix.c3d", o);
    ASSERT_TRUE(r.ok());
    EXPECT_TRUE(compareTrials(plain->trial, r->trial).same());
    // Consecutive ranges, in order, that together cover every frame's bytes exactly once.
    ASSERT_FALSE(done.empty());
    const std::size_t frameBytes = 30 * 16;
    EXPECT_GE(done.front().first, 512u * 2);
    for (std::size_t i = 1; i < done.size(); ++i)
        EXPECT_EQ(done[i].first, done[i - 1].first + done[i - 1].second);
    EXPECT_EQ(done.back().first + done.back().second - done.front().first, 60000 * frameBytes);
    EXPECT_LE(done.back().first + done.back().second, bytes.size());
}
