// SPDX-License-Identifier: GPL-3.0-or-later
// C3D reliability (issue 10): the analog layout the bytes fit, non-finite coordinates, frame
// counts with no data behind them, first frames C3D cannot hold, and 0,0,0 samples that are
// valid. Files are generated here (our writer, then header or parameter bytes changed), plus
// one real file of the shared data folder when it is there.
#include "c3d_test_helpers.h"

#include <trajfill/fill/batch.h>
#include <trajfill/fill/fill_method.h>
#include <trajfill/io/formats.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <iterator>
#include <limits>
#include <trial_builders.h>

namespace fs = std::filesystem;
using namespace trajfill;
using namespace trajfill::test;

namespace {

const TrialFormat& c3d()
{
    return *builtinFormats().find("c3d");
}

bool anyWarning(const ReadOutcome& o, const std::string& needle)
{
    for (const auto& w : o.warnings)
        if (w.find(needle) != std::string::npos)
            return true;
    return false;
}

std::string allWarnings(const ReadOutcome& o)
{
    std::string s;
    for (const auto& w : o.warnings)
        s += w + "\n";
    return s;
}

unsigned u16At(const std::vector<std::byte>& b, std::size_t at)
{
    return static_cast<unsigned>(b[at]) | (static_cast<unsigned>(b[at + 1]) << 8);
}

void putU16(std::vector<std::byte>& b, std::size_t at, unsigned v)
{
    b[at] = static_cast<std::byte>(v & 0xFF);
    b[at + 1] = static_cast<std::byte>((v >> 8) & 0xFF);
}

void putF32(std::vector<std::byte>& b, std::size_t at, float v)
{
    std::memcpy(b.data() + at, &v, 4);
}

float f32At(const std::vector<std::byte>& b, std::size_t at)
{
    float v;
    std::memcpy(&v, b.data() + at, 4);
    return v;
}

std::size_t dataStartOf(const std::vector<std::byte>& b)
{
    return (u16At(b, 16) - 1) * 512;
}

/// Byte offset of the value of parameter `name` (first match) in a file our writer made.
std::size_t paramValueAt(const std::vector<std::byte>& b, const std::string& name)
{
    const std::size_t start = (static_cast<std::size_t>(b[0]) - 1) * 512 + 4;
    std::size_t pos = start;
    while (pos + 2 < b.size()) {
        const auto len = static_cast<std::int8_t>(b[pos]);
        const auto id = static_cast<std::int8_t>(b[pos + 1]);
        if (len == 0)
            break;
        const std::size_t n = static_cast<std::size_t>(std::abs(static_cast<int>(len)));
        const std::string nm(reinterpret_cast<const char*>(b.data() + pos + 2), n);
        const std::size_t offPos = pos + 2 + n;
        const auto off = static_cast<std::int16_t>(u16At(b, offPos));
        if (id > 0 && nm == name) {
            const std::size_t nd = static_cast<std::size_t>(b[offPos + 3]);
            return offPos + 4 + nd;
        }
        if (off <= 0)
            break;
        pos = offPos + static_cast<std::size_t>(off);
    }
    ADD_FAILURE() << "parameter " << name << " not found";
    return 0;
}

std::vector<std::byte> writeC3dBytes(const Trial& t)
{
    std::vector<std::byte> bytes;
    const auto st = c3d().write(t, bytes, {});
    EXPECT_TRUE(st.ok()) << (st ? "" : st.error().describe());
    return bytes;
}

/// Two markers and two analog channels of `spf` samples per frame, numbered so that a misread
/// layout shows (every analog value differs from every coordinate).
Trial withAnalog(std::size_t frames, int spf, double analogRate)
{
    Trial t = makeHelix(frames, 2, 100.0);
    t.analog.rate = analogRate;
    t.analog.samplesPerFrame = spf;
    t.analog.labels = { "Fx", "Fy" };
    t.analog.units = { "N", "N" };
    t.analog.channels.assign(2, std::vector<float>(frames * static_cast<std::size_t>(spf)));
    for (std::size_t c = 0; c < 2; ++c)
        for (std::size_t i = 0; i < t.analog.channels[c].size(); ++i)
            t.analog.channels[c][i] = -5000.0f - static_cast<float>(c * 100000 + i);
    return t;
}

} // namespace

// ---------------------------------------------------------------- point 1: the analog layout

TEST(C3dLayout, HeaderSamplesPerFrameTheDataFitWinsOverTheRateRatio)
{
    // The file: the header says 7 analog samples per frame, ANALOG:RATE / POINT:RATE says 1
    // (the analog rate was written as the point rate), and the data hold 7. Here the header's
    // analog word count (word 3) is also off (7, not 7 x 2 channels), which made the reader fall
    // back on the rate ratio and read analog words as coordinates.
    const Trial t = withAnalog(50, 7, 100.0);
    auto bytes = writeC3dBytes(t);
    ASSERT_EQ(u16At(bytes, 4), 14u);
    ASSERT_EQ(u16At(bytes, 18), 7u);
    putU16(bytes, 4, 7);
    const auto r = c3d().read(bytes, "spf7.c3d", {});
    ASSERT_TRUE(r.ok()) << r.error().describe();
    EXPECT_EQ(r->trial.frameCount(), 50u) << allWarnings(*r);
    for (const auto& m : r->trial.markers)
        EXPECT_EQ(m.traj.validCount(), 50u) << m.label << ": fake gaps\n" << allWarnings(*r);
    EXPECT_EQ(r->trial.analog.samplesPerFrame, 7);
    ASSERT_EQ(r->trial.analog.channelCount(), 2u);
    EXPECT_EQ(r->trial.analog.channels[1], t.analog.channels[1]);
    // One warning naming both values and what the data fit.
    EXPECT_TRUE(anyWarning(*r, "fits only 7")) << allWarnings(*r);
    EXPECT_TRUE(anyWarning(*r, "ANALOG:RATE / POINT:RATE says 1")) << allWarnings(*r);
}

TEST(C3dLayout, RateRatioTheDataFitWinsOverTheHeader)
{
    // The reverse: the header says 7 per channel (words 3 and 10), ANALOG:RATE / POINT:RATE 1,
    // and the data hold 1.
    const Trial t = withAnalog(60, 1, 100.0);
    auto bytes = writeC3dBytes(t);
    putU16(bytes, 4, 14);
    putU16(bytes, 18, 7);
    const auto r = c3d().read(bytes, "spf1.c3d", {});
    ASSERT_TRUE(r.ok()) << r.error().describe();
    EXPECT_EQ(r->trial.frameCount(), 60u) << allWarnings(*r);
    for (const auto& m : r->trial.markers)
        EXPECT_EQ(m.traj.validCount(), 60u) << m.label << "\n" << allWarnings(*r);
    EXPECT_EQ(r->trial.analog.samplesPerFrame, 1);
    ASSERT_EQ(r->trial.analog.channelCount(), 2u);
    EXPECT_EQ(r->trial.analog.channels[0], t.analog.channels[0]);
    EXPECT_TRUE(anyWarning(*r, "fits only 1")) << allWarnings(*r);
    EXPECT_TRUE(anyWarning(*r, "says 7")) << allWarnings(*r);
}

TEST(C3dLayout, NoLayoutFitsTheDataIsSaid)
{
    // Header 7, rate ratio 3, data 1: nothing fits; the reader says so instead of guessing silently.
    const Trial t = withAnalog(40, 1, 300.0);
    auto bytes = writeC3dBytes(t);
    putU16(bytes, 4, 14);
    putU16(bytes, 18, 7);
    const auto r = c3d().read(bytes, "nofit.c3d", {});
    ASSERT_TRUE(r.ok()) << r.error().describe();
    EXPECT_TRUE(anyWarning(*r, "fits none of them")) << allWarnings(*r);
    EXPECT_TRUE(anyWarning(*r, "says 7")) << allWarnings(*r);
    EXPECT_TRUE(anyWarning(*r, "says 3")) << allWarnings(*r);
}

TEST(C3dLayout, AgreeingSourcesGiveNoLayoutWarning)
{
    const Trial t = withAnalog(30, 4, 400.0);
    const auto bytes = writeC3dBytes(t);
    const auto r = c3d().read(bytes, "agree.c3d", {});
    ASSERT_TRUE(r.ok()) << r.error().describe();
    EXPECT_EQ(r->trial.analog.samplesPerFrame, 4);
    EXPECT_FALSE(anyWarning(*r, "analog samples per frame")) << allWarnings(*r);
    EXPECT_EQ(r->trial.analog.channels[1], t.analog.channels[1]);
}

// ---------------------------------------------------------------- point 2: non-finite samples

TEST(C3dNonFinite, InfiniteAndNanCoordinatesAreMissingWithOneWarning)
{
    const Trial t = makeHelix(20, 2);
    auto bytes = writeC3dBytes(t);
    const std::size_t ds = dataStartOf(bytes);
    const std::size_t fb = 2 * 16;
    putF32(bytes, ds + 5 * fb + 0, std::numeric_limits<float>::infinity()); // M1 frame 5 x
    putF32(bytes, ds + 6 * fb + 4, -std::numeric_limits<float>::infinity()); // M1 frame 6 y
    putF32(bytes, ds + 7 * fb + 16 + 8, std::numeric_limits<float>::quiet_NaN()); // M2 frame 7 z
    const auto r = c3d().read(bytes, "inf.c3d", {});
    ASSERT_TRUE(r.ok()) << r.error().describe();
    const auto& m = r->trial.markers;
    EXPECT_FALSE(m[0].traj.isValid(5));
    EXPECT_FALSE(m[0].traj.isValid(6));
    EXPECT_FALSE(m[1].traj.isValid(7));
    EXPECT_EQ(m[0].traj.validCount() + m[1].traj.validCount(), 37u);
    for (const auto& mk : m)
        for (std::size_t f = 0; f < mk.traj.frameCount(); ++f)
            EXPECT_TRUE(std::isfinite(mk.traj.x[f]) && std::isfinite(mk.traj.y[f]) && std::isfinite(mk.traj.z[f]));
    int mentions = 0;
    for (const auto& w : r->warnings)
        mentions += w.find("infinite or NaN") != std::string::npos ? 1 : 0;
    EXPECT_EQ(mentions, 1) << allWarnings(*r);
    EXPECT_TRUE(anyWarning(*r, "3 sample(s)")) << allWarnings(*r);

    // linear over the gaps they left: every filled value finite.
    BatchFillOptions o;
    o.method = "linear";
    o.checkSuspect = false;
    const auto plan = planBatchFill(r->trial, o);
    ASSERT_TRUE(plan.ok()) << plan.error().describe();
    EXPECT_EQ(plan->filled, 2);
    for (const auto& p : plan->patches)
        for (std::size_t i = 0; i < p.x.size(); ++i)
            EXPECT_TRUE(std::isfinite(p.x[i]) && std::isfinite(p.y[i]) && std::isfinite(p.z[i]));
}

namespace {

/// A method that answers with an infinite coordinate in the middle of the gap.
class InfiniteFill final : public FillMethod
{
public:
    explicit InfiniteFill(double bad)
        : m_bad(bad)
    {
    }
    std::string id() const override { return "test-infinite"; }
    std::string displayName() const override { return "Test: infinite"; }
    std::string description() const override { return "returns a non-finite value"; }
    FillRequirements requirements(const ParamValues&, std::int64_t) const override { return {}; }
    Result<FillOutcome> fill(const FillRequest& req) const override
    {
        const auto n = static_cast<std::size_t>(req.gap.size());
        std::vector<double> x(n, 1.0), y(n, 2.0), z(n, 3.0);
        y[n / 2] = m_bad;
        FillOutcome o;
        o.patch = TrajectoryPatch::filled(req.marker, req.gap, std::move(x), std::move(y), std::move(z));
        o.chosenMethod = id();
        return o;
    }

private:
    double m_bad;
};

} // namespace

TEST(FillFiniteCheck, ANonFiniteResultIsARefusalNeverFilled)
{
    Trial t = makeHelix(40, 1);
    punch(t, 0, 10, 15);
    for (const double bad : { std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
             std::numeric_limits<double>::quiet_NaN() }) {
        FillRegistry reg;
        reg.add(std::make_unique<InfiniteFill>(bad));
        const FillMethod* m = reg.find("test-infinite");
        ASSERT_NE(m, nullptr);
        // Directly, as the editor calls it.
        const auto one = m->fill({ &t, 0, { 10, 15 }, {} });
        ASSERT_FALSE(one.ok());
        EXPECT_EQ(one.error().code, ErrorCode::Refused);
        EXPECT_NE(one.error().message.find("non-finite"), std::string::npos) << one.error().message;
        EXPECT_NE(one.error().message.find("frame 13"), std::string::npos) << one.error().message;
        // Through a batch fill, as the CLI calls it.
        BatchFillOptions o;
        o.method = "test-infinite";
        o.registry = &reg;
        o.checkSuspect = false;
        const auto plan = planBatchFill(t, o);
        ASSERT_TRUE(plan.ok()) << plan.error().describe();
        EXPECT_EQ(plan->filled, 0);
        EXPECT_EQ(plan->refused, 1);
        EXPECT_TRUE(plan->patches.empty());
        ASSERT_EQ(plan->gaps.size(), 1u);
        EXPECT_EQ(plan->gaps[0].status, GapFillStatus::Refused);
        EXPECT_NE(plan->gaps[0].message.find("not filled"), std::string::npos) << plan->gaps[0].message;
    }
}

TEST(FillFiniteCheck, BuiltinMethodsStillFill)
{
    Trial t = makeHelix(80, 1);
    punch(t, 0, 30, 36);
    for (const char* id : { "linear", "cubic-spline", "auto" }) {
        const FillMethod* m = builtinFillMethods().find(id);
        ASSERT_NE(m, nullptr) << id;
        EXPECT_EQ(m->id(), id);
        const auto r = m->fill({ &t, 0, { 30, 36 }, {} });
        ASSERT_TRUE(r.ok()) << id << ": " << r.error().describe();
        EXPECT_EQ(r->patch.x.size(), 6u);
    }
}

// ---------------------------------------------------------------- point 3: counts with no data

TEST(C3dCounts, FramesClaimedWithNoPointOrAnalogDataReadAsNone)
{
    Trial t;
    t.frameRate = 100.0;
    t.setFrameCountHint(70000); // the writer then writes TRIAL:ACTUAL_*_FIELD and POINT:LONG_FRAMES
    auto bytes = writeC3dBytes(t);
    ASSERT_LT(bytes.size(), 4096u);
    for (const std::uint32_t claim : { 4294967295u, 50000000u }) {
        const std::size_t end = paramValueAt(bytes, "ACTUAL_END_FIELD");
        putU16(bytes, end, claim & 0xFFFF);
        putU16(bytes, end + 2, claim >> 16);
        putF32(bytes, paramValueAt(bytes, "LONG_FRAMES"), static_cast<float>(claim));
        const auto r = c3d().read(bytes, "claims.c3d", {});
        ASSERT_TRUE(r.ok()) << r.error().describe();
        EXPECT_EQ(r->trial.frameCount(), 0u) << claim;
        EXPECT_TRUE(anyWarning(*r, "holds no point or analog data")) << allWarnings(*r);
        // And the text export of it is small.
        std::vector<std::byte> text;
        ASSERT_TRUE(builtinFormats().find("trc")->write(r->trial, text, {}).ok());
        EXPECT_LT(text.size(), 4096u);
    }
}

TEST(C3dCounts, ClaimedFramesBeyondTheBytesAreBounded)
{
    // Points present, a claim of 2^32-1 frames: the frames the bytes hold, nothing allocated for more.
    const Trial t = makeHelix(70000, 1);
    auto bytes = writeC3dBytes(t);
    const std::size_t end = paramValueAt(bytes, "ACTUAL_END_FIELD");
    putU16(bytes, end, 0xFFFF);
    putU16(bytes, end + 2, 0xFFFF);
    const auto r = c3d().read(bytes, "bounded.c3d", {});
    ASSERT_TRUE(r.ok()) << r.error().describe();
    EXPECT_EQ(r->trial.frameCount(), 70000u);
}

// ---------------------------------------------------------------- point 5: first frames

TEST(C3dFirstFrame, ANegativeFirstFrameKeepsEveryFrame)
{
    Trial t = makeHelix(100, 2);
    t.firstFrame = -5;
    FillRecord rec;
    rec.marker = "M1";
    rec.range = { 10, 15 };
    rec.method = "linear";
    t.fills.push_back(rec);
    const auto bytes = writeC3dBytes(t);
    // Other software sees frames 1..100.
    EXPECT_EQ(u16At(bytes, 6), 1u);
    EXPECT_EQ(u16At(bytes, 8), 100u);
    const auto r = c3d().read(bytes, "minus5.c3d", {});
    ASSERT_TRUE(r.ok()) << r.error().describe();
    EXPECT_EQ(r->trial.frameCount(), 100u);
    EXPECT_EQ(r->trial.firstFrame, -5);
    EXPECT_TRUE(anyWarning(*r, "-5")) << allWarnings(*r);
    ASSERT_EQ(r->trial.fills.size(), 1u);
    EXPECT_EQ(r->trial.fills[0].range.begin, 10);
    EXPECT_EQ(r->trial.fills[0].range.end, 15);
    for (std::size_t m = 0; m < 2; ++m)
        EXPECT_EQ(r->trial.markers[m].traj.validCount(), 100u);

    // The writer says so when it writes, not only the reader when it reads back.
    std::vector<std::string> said;
    WriteOptions o;
    o.warnings = &said;
    std::vector<std::byte> out;
    ASSERT_TRUE(c3d().write(t, out, o).ok());
    ASSERT_EQ(said.size(), 1u);
    EXPECT_NE(said[0].find("from -5"), std::string::npos) << said[0];
    EXPECT_NE(said[0].find("numbered from 1"), std::string::npos) << said[0];
    said.clear();
    t.firstFrame = 1;
    ASSERT_TRUE(c3d().write(t, out, o).ok());
    EXPECT_TRUE(said.empty());
}

TEST(C3dWriter, ACoordinateBeyondFloatRangeIsRefusedNotWrittenAsInfinity)
{
    Trial t = makeHelix(20, 2);
    t.markers[1].traj.x[7] = 3.5e38; // a fill between samples near the float limit overshot it
    std::vector<std::byte> out;
    const auto st = c3d().write(t, out, {});
    ASSERT_FALSE(st.ok());
    EXPECT_NE(st.error().message.find("M2 at frame 8"), std::string::npos) << st.error().message;
    t.markers[1].traj.x[7] = 3.0e38; // representable: written
    EXPECT_TRUE(c3d().write(t, out, {}).ok());
    t.markers[1].traj.valid[7] = 0; // a missing sample's coordinates do not matter
    t.markers[1].traj.x[7] = std::numeric_limits<double>::infinity();
    EXPECT_TRUE(c3d().write(t, out, {}).ok());
}

TEST(C3dFirstFrame, AFirstFrameBeyond32BitsDoesNotWrap)
{
    Trial t = makeHelix(100, 1);
    t.firstFrame = 5000000000LL;
    const auto bytes = writeC3dBytes(t);
    const auto r = c3d().read(bytes, "5e9.c3d", {});
    ASSERT_TRUE(r.ok()) << r.error().describe();
    EXPECT_EQ(r->trial.frameCount(), 100u);
    EXPECT_EQ(r->trial.firstFrame, 5000000000LL);
    EXPECT_TRUE(anyWarning(*r, "5000000000")) << allWarnings(*r);
}

TEST(C3dFirstFrame, RepresentableFirstFramesAreWrittenAsTheyAre)
{
    for (const std::int64_t first :
        { std::int64_t { 0 }, std::int64_t { 1 }, std::int64_t { 70000 }, std::int64_t { 4294967295LL - 99 } }) {
        Trial t = makeHelix(100, 1);
        t.firstFrame = first;
        const auto bytes = writeC3dBytes(t);
        const auto r = c3d().read(bytes, "first.c3d", {});
        ASSERT_TRUE(r.ok()) << r.error().describe();
        EXPECT_EQ(r->trial.frameCount(), 100u) << first;
        EXPECT_EQ(r->trial.firstFrame, first);
        EXPECT_FALSE(anyWarning(*r, "restores")) << allWarnings(*r);
    }
}

// ---------------------------------------------------------------- point 7: 0,0,0 samples

TEST(C3dZeroSamples, ModelOutputsKeepValidZerosAndMarkersWriteBackBitForBit)
{
    // LASI: a physical marker; LHipPower: a model output by name; GlobalOrigin: a computed point.
    Trial t = makeTrial(
        30, { "LASI", "LHipPower", "GlobalOrigin" },
        [](std::size_t m, std::size_t i) {
            if (m == 2 || (i % 5 == 0))
                return std::array<double, 3> { 0.0, 0.0, 0.0 };
            return std::array<double, 3> { 1.0 + static_cast<double>(i), 2.0 * static_cast<double>(m), 3.0 };
        },
        100.0, true);
    for (auto& mk : t.markers)
        for (std::size_t f = 0; f < 30; ++f)
            mk.traj.residual[f] = 0.5f; // written as the residual word 0.5 / |scale|
    const auto bytes = writeC3dBytes(t);
    const auto r = readTrialBytes(bytes, "zeros.c3d");
    ASSERT_TRUE(r.ok()) << r.error().describe();
    const auto& m = r->trial.markers;
    EXPECT_EQ(m[0].role, PointRole::Marker);
    EXPECT_NE(m[1].role, PointRole::Marker);
    EXPECT_NE(m[2].role, PointRole::Marker);
    EXPECT_EQ(m[0].traj.validCount(), 24u); // frames 0, 5, ... at 0,0,0: missing for a marker
    EXPECT_EQ(m[1].traj.validCount(), 30u);
    EXPECT_EQ(m[2].traj.validCount(), 30u);
    EXPECT_TRUE(m[1].traj.isValid(5));
    EXPECT_EQ(m[1].traj.x[5], 0.0);
    // Untouched, the trial is written back bit for bit, the marker's zero samples too.
    const auto again = writeC3dBytes(r->trial);
    const std::size_t ds = dataStartOf(bytes);
    ASSERT_EQ(dataStartOf(again), ds);
    ASSERT_EQ(again.size(), bytes.size());
    EXPECT_TRUE(std::equal(
        bytes.begin() + static_cast<std::ptrdiff_t>(ds), bytes.end(), again.begin() + static_cast<std::ptrdiff_t>(ds)))
        << "point data changed on a read-write";
    EXPECT_GE(f32At(again, ds + 0 * 48 + 12), 0.0f); // LASI frame 0: 0,0,0 with its residual word
}

namespace {

std::vector<std::byte> slurpShared(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    std::vector<char> c((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<std::byte> bytes(c.size());
    std::memcpy(bytes.data(), c.data(), c.size());
    return bytes;
}

} // namespace

TEST(C3dZeroSamples, RealFileWithZeroMarkersIsWrittenBackWordForWord)
{
    // sample33/bigparlove.c3d (C3D.ORG, Intel float; see ../shared/data/c3d-org-samples/PROVENANCE.md):
    // ORIGINGlobal and ORIGINVGlobal are at exactly 0,0,0 with residual 0 in all 323 frames
    // (ezc3d: valid_zero 323 each). No role rule names them (not in POINT:ANGLES..POWERS, and
    // "ORIGIN" in capitals is not the "Origin" rule), so they are physical markers for TrajFill and
    // their zeros read as missing; written back, every sample with a valid residual (x, y, z and
    // the residual word), those included, is the file's own bytes.
    const fs::path p = fs::path(TRAJFILL_SHARED_DATA_DIR) / "c3d-org-samples/sample33/bigparlove.c3d";
    if (!fs::exists(p))
        GTEST_SKIP() << p << " not found (shared data absent); skipped";
    const auto bytes = slurpShared(p);
    const auto r = readTrialBytes(bytes, p.string());
    ASSERT_TRUE(r.ok()) << r.error().describe();
    const Trial& t = r->trial;
    for (const char* label : { "ORIGINGlobal", "ORIGINVGlobal" }) {
        const int m = t.findMarker(label);
        ASSERT_GE(m, 0) << label;
        const Trajectory& tr = t.markers[static_cast<std::size_t>(m)].traj;
        EXPECT_EQ(tr.validCount(), 0u) << label;
        EXPECT_EQ(tr.residual[100], 0.0f) << label << ": the residual word is kept";
    }
    const auto out = writeC3dBytes(t);
    const std::size_t ds0 = dataStartOf(bytes), ds1 = dataStartOf(out);
    const std::size_t nPoints = t.markers.size();
    const std::size_t fb0 = (nPoints * 4 + static_cast<std::size_t>(u16At(bytes, 4))) * 4;
    const std::size_t fb1 = (nPoints * 4 + static_cast<std::size_t>(u16At(out, 4))) * 4;
    std::size_t compared = 0, differ = 0, zeros = 0;
    for (std::size_t f = 0; f < t.frameCount(); ++f)
        for (std::size_t m = 0; m < nPoints; ++m) {
            const std::size_t a = ds0 + f * fb0 + m * 16, b = ds1 + f * fb1 + m * 16;
            if (!(f32At(bytes, a + 12) >= 0.0f))
                continue;
            ++compared;
            zeros += f32At(bytes, a) == 0.0f && f32At(bytes, a + 4) == 0.0f && f32At(bytes, a + 8) == 0.0f ? 1 : 0;
            differ += std::memcmp(bytes.data() + a, out.data() + b, 16) != 0 ? 1 : 0;
        }
    EXPECT_EQ(zeros, 646u);
    EXPECT_EQ(compared, 65063u);
    EXPECT_EQ(differ, 0u) << "of " << compared << " samples";
}

TEST(C3dZeroSamples, RealFileWithValidZeroComputedPointsKeepsThem)
{
    // btkdata/others/FunctionalLHip.c3d (BTK test data, DEC int16; see ../shared/data/btkdata/PROVENANCE.md):
    // LeftHipCenter and RightHipCenter are computed points ("Center") at exactly 0,0,0 with a valid
    // residual in all 1577 frames (ezc3d: valid_zero 1577 each): valid samples, kept through a
    // write and a read; the physical markers of the file that are 0,0,0 (LFHD ...) read as missing
    // and come back so.
    const fs::path p = fs::path(TRAJFILL_SHARED_DATA_DIR) / "btkdata/others/FunctionalLHip.c3d";
    if (!fs::exists(p))
        GTEST_SKIP() << p << " not found (shared data absent); skipped";
    const auto r = readTrialFile(p.string());
    ASSERT_TRUE(r.ok()) << r.error().describe();
    const Trial& t = r->trial;
    ASSERT_EQ(t.frameCount(), 1577u);
    for (const char* label : { "LeftHipCenter", "RightHipCenter" }) {
        const int m = t.findMarker(label);
        ASSERT_GE(m, 0) << label;
        const Marker& mk = t.markers[static_cast<std::size_t>(m)];
        EXPECT_NE(mk.role, PointRole::Marker) << label;
        EXPECT_EQ(mk.traj.validCount(), 1577u) << label;
        EXPECT_EQ(mk.traj.x[700], 0.0);
    }
    const int lfhd = t.findMarker("LFHD");
    ASSERT_GE(lfhd, 0);
    EXPECT_EQ(t.markers[static_cast<std::size_t>(lfhd)].traj.validCount(), 0u);
    Trial back;
    roundTrip(t, "FunctionalLHip.c3d", &back);
    for (std::size_t m = 0; m < t.markers.size(); ++m) {
        const Trajectory& a = t.markers[m].traj;
        const Trajectory& b = back.markers[m].traj;
        EXPECT_EQ(a.valid, b.valid) << t.markers[m].label;
        EXPECT_EQ(a.residual, b.residual) << t.markers[m].label;
    }
}
