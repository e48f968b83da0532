// SPDX-License-Identifier: GPL-3.0-or-later
// C3D reader on the committed real files (tests/data/c3d, see PROVENANCE.md there). Expected
// values come from ezc3d's view of the same files (facts-ezc3d-excerpt.json) and from the
// per-file facts in PROVENANCE.md, never from our own output.
#include "c3d_test_helpers.h"

#include <trajfill/gaps/gaps.h>
#include <trajfill/io/formats.h>

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <iterator>
#include <limits>
#include <sstream>
#include <trial_builders.h>

namespace fs = std::filesystem;
using namespace trajfill;
using namespace trajfill::test;

namespace {

const fs::path kDir = fs::path(TRAJFILL_TEST_DATA_DIR) / "c3d";

const Json& excerpt()
{
    static const Json j = [] {
        std::ifstream in(kDir / "facts-ezc3d-excerpt.json", std::ios::binary);
        std::stringstream ss;
        ss << in.rdbuf();
        return Json::parse(ss.str());
    }();
    return j;
}

std::vector<std::byte> slurp(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    std::vector<char> c((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<std::byte> out(c.size());
    std::memcpy(out.data(), c.data(), c.size());
    return out;
}

const TrialFormat& c3d()
{
    return *builtinFormats().find("c3d");
}

ReadOutcome readOk(const std::string& file)
{
    auto r = readTrialFile((kDir / file).string());
    EXPECT_TRUE(r.ok()) << file << ": " << (r ? "" : r.error().describe());
    if (!r)
        return {};
    return std::move(r.value());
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

} // namespace

// Every committed file ezc3d reads: points, frames, first frame, rate, labels, missing counts and
// the coordinates of three frames as ezc3d saw them.
class C3dFacts : public ::testing::TestWithParam<std::string>
{
};

TEST_P(C3dFacts, MatchesIndependentReader)
{
    const Json& f = excerpt()["files"][GetParam()];
    ASSERT_FALSE(f.has("error"));
    const auto o = readOk(GetParam());
    checkAgainstFacts(o.trial, f, GetParam(), 1e-3);
    EXPECT_EQ(o.trial.analog.channelCount(), static_cast<std::size_t>(f["analog_channels"].num));
    if (f["analog_channels"].num > 0) {
        EXPECT_EQ(o.trial.analog.samplesPerFrame, static_cast<int>(f["analog_samples_per_frame"].num));
    }
}

INSTANTIATE_TEST_SUITE_P(RealFiles, C3dFacts,
    ::testing::Values("Eb015pi.c3d", "Eb015pr.c3d", "Eb015vi.c3d", "Eb015vr.c3d", "dec_int.c3d", "dec_real.c3d",
        "pc_int.c3d", "pc_real.c3d", "gait-raw.c3d", "kyowadengyo.c3d", "emgwl.c3d", "16_07.c3d"),
    FileParamName());

// The six encodings of sample01 (and sample02) hold one trial: same labels, same validity,
// same coordinates (exactly between float files, within the int16 step between int and float).
struct VariantCase
{
    const char* reference;
    const char* other;
    double tolerance;
    const char* detail;
    std::size_t events; ///< of `other`, per PROVENANCE.md (dec_int has 8 header events, its siblings 9)
};

class C3dVariants : public ::testing::TestWithParam<VariantCase>
{
};

TEST_P(C3dVariants, SameTrialWhateverTheEncoding)
{
    const auto& c = GetParam();
    const auto a = readOk(c.reference);
    const auto b = readOk(c.other);
    ASSERT_EQ(a.trial.markers.size(), b.trial.markers.size());
    ASSERT_EQ(a.trial.frameCount(), b.trial.frameCount());
    EXPECT_EQ(b.trial.source.detail.rfind(c.detail, 0), 0u) << b.trial.source.detail;
    EXPECT_DOUBLE_EQ(a.trial.frameRate, b.trial.frameRate);
    std::size_t compared = 0;
    for (std::size_t m = 0; m < a.trial.markers.size(); ++m) {
        const auto& ta = a.trial.markers[m].traj;
        const auto& tb = b.trial.markers[m].traj;
        EXPECT_EQ(a.trial.markers[m].label, b.trial.markers[m].label);
        for (std::size_t f = 0; f < ta.frameCount(); ++f) {
            ASSERT_EQ(ta.valid[f], tb.valid[f]) << a.trial.markers[m].label << " frame " << f;
            if (!ta.valid[f])
                continue;
            EXPECT_NEAR(ta.x[f], tb.x[f], c.tolerance);
            EXPECT_NEAR(ta.y[f], tb.y[f], c.tolerance);
            EXPECT_NEAR(ta.z[f], tb.z[f], c.tolerance);
            ++compared;
        }
    }
    EXPECT_GT(compared, 1000u);
    ASSERT_EQ(a.trial.analog.channelCount(), b.trial.analog.channelCount());
    for (std::size_t ch = 0; ch < a.trial.analog.channelCount(); ++ch) {
        ASSERT_EQ(a.trial.analog.channels[ch].size(), b.trial.analog.channels[ch].size());
        for (std::size_t s = 0; s < a.trial.analog.channels[ch].size(); ++s)
            ASSERT_NEAR(a.trial.analog.channels[ch][s], b.trial.analog.channels[ch][s],
                1e-4 * (1.0 + std::fabs(a.trial.analog.channels[ch][s])))
                << "channel " << ch << " sample " << s;
    }
    EXPECT_EQ(b.trial.events.size(), c.events);
    for (std::size_t e = 0; e < std::min(a.trial.events.size(), b.trial.events.size()); ++e) {
        EXPECT_EQ(a.trial.events[e].label, b.trial.events[e].label);
        EXPECT_NEAR(a.trial.events[e].time, b.trial.events[e].time, 1e-5);
    }
}

// Scale 0.08333 (sample01): int16 values are within half a step of the float file. Scale 0.2812
// (sample02): the files were converted separately and some samples differ by one int16 step.
INSTANTIATE_TEST_SUITE_P(Sample01And02, C3dVariants,
    ::testing::Values(VariantCase { "Eb015pr.c3d", "Eb015vr.c3d", 1e-4, "DEC float", 3 },
        VariantCase { "Eb015pr.c3d", "Eb015sr.c3d", 1e-4, "MIPS float", 3 },
        VariantCase { "Eb015pi.c3d", "Eb015vi.c3d", 1e-9, "DEC int16", 3 },
        VariantCase { "Eb015pi.c3d", "Eb015si.c3d", 1e-9, "MIPS int16", 3 },
        VariantCase { "Eb015pr.c3d", "Eb015pi.c3d", 0.0834 / 2 + 1e-3, "Intel int16", 3 },
        VariantCase { "pc_real.c3d", "dec_real.c3d", 1e-4, "DEC float", 9 },
        VariantCase { "pc_real.c3d", "sgi_real.c3d", 1e-4, "MIPS float", 9 },
        VariantCase { "pc_int.c3d", "dec_int.c3d", 0.2813, "DEC int16", 8 },
        VariantCase { "pc_int.c3d", "sgi_int.c3d", 1e-9, "MIPS int16", 9 },
        VariantCase { "pc_real.c3d", "pc_int.c3d", 0.2813, "Intel int16", 9 }));

TEST(C3dReader, MipsFilesMatchWhatEzc3dSawInTheirIntelSiblings)
{
    // ezc3d refuses MIPS; the Intel file of the same trial says what the numbers must be.
    ASSERT_TRUE(excerpt()["files"]["Eb015si.c3d"].has("error"));
    checkAgainstFacts(readOk("Eb015si.c3d").trial, excerpt()["files"]["Eb015pi.c3d"], "Eb015si", 1e-3);
    checkAgainstFacts(readOk("Eb015sr.c3d").trial, excerpt()["files"]["Eb015pr.c3d"], "Eb015sr", 1e-3);
    checkAgainstFacts(readOk("sgi_int.c3d").trial, excerpt()["files"]["pc_int.c3d"], "sgi_int", 1e-3);
    checkAgainstFacts(readOk("sgi_real.c3d").trial, excerpt()["files"]["pc_real.c3d"], "sgi_real", 1e-3);
}

TEST(C3dReader, FillsTrialDetails)
{
    // PROVENANCE: Eb015pi: Intel int16 (scale 0.08333), analog 16 ch @200 Hz, events 3, 50 Hz.
    const auto o = readOk("Eb015pi.c3d");
    const Trial& t = o.trial;
    EXPECT_EQ(t.source.format, "c3d");
    EXPECT_EQ(t.source.detail.rfind("Intel int16 (scale 0.0833", 0), 0u) << t.source.detail;
    ASSERT_TRUE(t.c3d.has_value());
    EXPECT_EQ(t.c3d->processor, C3dMeta::Processor::Intel);
    EXPECT_FALSE(t.c3d->floatStorage);
    EXPECT_NEAR(t.c3d->pointScale, 0.08333, 1e-4);
    EXPECT_EQ(t.analog.channelCount(), 16u);
    EXPECT_DOUBLE_EQ(t.analog.rate, 200.0);
    EXPECT_EQ(t.analog.channels.front().size(), t.frameCount() * 4);
    EXPECT_EQ(t.events.size(), 3u);
    EXPECT_EQ(t.units, "mm");
    ASSERT_FALSE(t.markers.empty());
    EXPECT_TRUE(t.markers[0].traj.hasResidual());
    EXPECT_EQ(t.markers[0].traj.cameraMask.size(), t.frameCount());
    for (const auto& m : t.markers)
        for (std::size_t f = 0; f < t.frameCount(); ++f) {
            if (m.traj.valid[f]) {
                ASSERT_GE(m.traj.residual[f], 0.0f);
            } else {
                ASSERT_LT(m.traj.residual[f], 0.0f);
            }
        }
    // Every group and parameter is kept in file order; the first item is a group.
    ASSERT_FALSE(t.c3d->items.empty());
    EXPECT_TRUE(t.c3d->items.front().isGroup);
    EXPECT_EQ(t.c3d->header.size(), 512u);
    EXPECT_EQ(t.c3d->analogRaw.size(), t.frameCount() * 16 * 4 * 2);
}

TEST(C3dReader, RealGapsAreMissingSamples)
{
    // PROVENANCE sample03: real gaps LASI 28 fr/1 seg, RASI 28 fr/1 seg, LANK 16 fr/1 seg.
    const auto o = readOk("gait-raw.c3d");
    const Trial& t = o.trial;
    for (const auto& [label, missing] :
        std::vector<std::pair<std::string, std::size_t>> { { "LASI", 28 }, { "RASI", 28 }, { "LANK", 16 } }) {
        const int m = t.findMarker(label);
        ASSERT_GE(m, 0) << label;
        const auto& tr = t.markers[static_cast<std::size_t>(m)].traj;
        EXPECT_EQ(t.frameCount() - tr.validCount(), missing) << label;
        const auto gaps = findGaps(tr);
        EXPECT_EQ(gaps.size(), 1u) << label;
    }
}

TEST(C3dReader, MoreThan255PointsUseLabels2)
{
    // PROVENANCE cmu-walk 16_07: DEC int16, 330 points -> POINT:LABELS + LABELS2, subject prefix kept.
    const auto o = readOk("16_07.c3d");
    ASSERT_EQ(o.trial.markers.size(), 330u);
    ASSERT_TRUE(o.trial.c3d.has_value());
    bool haveLabels2 = false;
    for (const auto& it : o.trial.c3d->items)
        haveLabels2 = haveLabels2 || (!it.isGroup && it.name == "LABELS2");
    EXPECT_TRUE(haveLabels2);
    const Json& labels = excerpt()["files"]["16_07.c3d"]["labels"];
    EXPECT_EQ(o.trial.markers[300].label, labels[300].str);
    EXPECT_NE(o.trial.markers[0].label.find(':'), std::string::npos)
        << "subject prefix kept: " << o.trial.markers[0].label;
}

TEST(C3dReader, AnalogOnlyFile)
{
    // PROVENANCE sample30/emgwl: 0 points, 501 frames, analog 4 ch @1600 Hz, header first frame 0.
    const auto o = readOk("emgwl.c3d");
    EXPECT_TRUE(o.trial.markers.empty());
    EXPECT_EQ(o.trial.frameCount(), 501u);
    EXPECT_EQ(o.trial.firstFrame, 0);
    EXPECT_EQ(o.trial.analog.channelCount(), 4u);
    EXPECT_DOUBLE_EQ(o.trial.analog.rate, 1600.0);
    EXPECT_EQ(o.trial.analog.channels[0].size(), 501u * 32u);
}

TEST(C3dReader, HeaderFrameCountBeyondTheDataReadsWhatIsThere)
{
    // PROVENANCE sample27: header says frames 33-184 (152) but the file holds only 145 frames.
    const auto o = readOk("kyowadengyo.c3d");
    EXPECT_EQ(o.trial.frameCount(), 145u);
    EXPECT_EQ(o.trial.firstFrame, 33);
    EXPECT_TRUE(anyWarning(o, "152")) << allWarnings(o);
}

TEST(C3dReader, ParametersThatContradictTheHeader)
{
    // PROVENANCE sample13/Dance: POINT:DATA_START=0, POINT:FRAMES=500 but header and data hold 499,
    // 40 points, 65.053 Hz; ANALOG:OFFSET stored as float (ezc3d refuses the file for it).
    const auto o = readOk("Dance.c3d");
    EXPECT_EQ(o.trial.markers.size(), 40u);
    EXPECT_EQ(o.trial.frameCount(), 499u);
    EXPECT_NEAR(o.trial.frameRate, 65.053, 1e-3);
    EXPECT_EQ(o.trial.analog.channelCount(), 8u);
    EXPECT_TRUE(anyWarning(o, "POINT:FRAMES says 500")) << allWarnings(o);
    EXPECT_TRUE(anyWarning(o, "POINT:DATA_START")) << allWarnings(o);
}

TEST(C3dReader, DamagedParameterSectionRecoversWithWarning)
{
    // PROVENANCE sample18: corrupted parameter section (empty group, offset -1); 45 points,
    // 332 frames, 120 Hz, Intel int16. ezc3d gives up; we keep what precedes the damage.
    const auto r = readTrialFile((kDir / "bad_parameter_section.c3d").string());
    ASSERT_TRUE(r.ok()) << r.error().describe();
    EXPECT_EQ(r->trial.markers.size(), 45u);
    EXPECT_EQ(r->trial.frameCount(), 332u);
    EXPECT_NEAR(r->trial.frameRate, 120.0, 1e-6);
    EXPECT_TRUE(anyWarning(*r, "parameter section damaged")) << allWarnings(*r);
}

TEST(C3dReader, EmptyFileIsAClearError)
{
    const std::string p = (kDir / "empty.c3d").string();
    const auto r = c3d().read({}, p, {});
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Truncated);
    EXPECT_NE(r.error().message.find(p), std::string::npos);
    const auto viaFile = readTrialFile(p);
    ASSERT_FALSE(viaFile.ok());
    EXPECT_NE(viaFile.error().message.find("empty"), std::string::npos);
}

TEST(C3dReader, TextFileWithC3dNameIsNotC3d)
{
    const std::string p = (kDir / "text-named.c3d").string();
    const auto bytes = slurp(p);
    EXPECT_EQ(c3d().sniff(bytes), 0);
    const auto r = c3d().read(bytes, p, {});
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Malformed);
    EXPECT_NE(r.error().message.find(p), std::string::npos);
    EXPECT_NE(r.error().message.find("not a C3D file"), std::string::npos);
    // Through detection: whatever reads it (or nothing), no crash and no C3D claim.
    const auto any = readTrialFile(p);
    if (any) {
        EXPECT_NE(any->trial.source.format, "c3d");
    }
}

TEST(C3dReader, TruncatedFiles)
{
    const auto full = slurp(kDir / "pc_int.c3d");
    // Cut inside the data: the whole frames that are there, and a warning.
    {
        std::vector<std::byte> cut(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(full.size() / 2));
        const auto r = c3d().read(cut, "half.c3d", {});
        ASSERT_TRUE(r.ok()) << r.error().describe();
        EXPECT_GT(r->trial.frameCount(), 0u);
        EXPECT_LT(r->trial.frameCount(), 89u);
        EXPECT_TRUE(anyWarning(*r, "89")) << allWarnings(*r);
        // One warning says what the header and parameters claim and what is read; none calls a
        // count the data contradict "confirmed" (it read "POINT:FRAMES says 89 frames; using 44
        // (the header, which the data confirm)" after "the header says 89 frames but ...").
        int mentions = 0;
        for (const auto& w : r->warnings)
            mentions += w.find("89") != std::string::npos ? 1 : 0;
        EXPECT_EQ(mentions, 1) << allWarnings(*r);
        EXPECT_FALSE(anyWarning(*r, "confirm")) << allWarnings(*r);
        EXPECT_TRUE(anyWarning(*r, "reading " + std::to_string(r->trial.frameCount()))) << allWarnings(*r);
    }
    // Every shorter length: a trial or a clear error, never a crash.
    for (std::size_t n = 0; n < 6000 && n < full.size(); n += 7) {
        std::vector<std::byte> cut(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n));
        const auto r = c3d().read(cut, "cut.c3d", {});
        if (!r) {
            EXPECT_NE(r.error().message.find("cut.c3d"), std::string::npos) << n;
        }
    }
    // Header only.
    std::vector<std::byte> head(full.begin(), full.begin() + 512);
    const auto r = c3d().read(head, "head.c3d", {});
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Truncated);
}

TEST(C3dReader, ParameterSectionPastTheEnd)
{
    auto bytes = slurp(kDir / "pc_int.c3d");
    bytes[0] = std::byte { 200 }; // parameter block 200 of a 85-block file
    const auto r = c3d().read(bytes, "moved.c3d", {});
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Truncated);
    EXPECT_NE(r.error().message.find("parameter section"), std::string::npos);
    EXPECT_NE(r.error().message.find("moved.c3d"), std::string::npos);
}

TEST(C3dReader, HeaderFrameCountTooLargeTakesTheCountTheDataConfirm)
{
    auto bytes = slurp(kDir / "pc_real.c3d");
    // Header: last frame 60000 (the file holds 89 frames; POINT:FRAMES says 89).
    bytes[8] = std::byte { 0x60 };
    bytes[9] = std::byte { 0xEA };
    const auto r = c3d().read(bytes, "long-header.c3d", {});
    ASSERT_TRUE(r.ok()) << r.error().describe();
    EXPECT_EQ(r->trial.frameCount(), 89u);
    EXPECT_TRUE(anyWarning(*r, "60000")) << allWarnings(*r);
}

TEST(C3dReader, SniffRecognisesContentNotName)
{
    const auto bytes = slurp(kDir / "sgi_real.c3d");
    EXPECT_GE(c3d().sniff(std::span(bytes).first(4096)), 90);
    const auto r = readTrialBytes(bytes, "renamed.txt");
    ASSERT_TRUE(r.ok()) << r.error().describe();
    EXPECT_EQ(r->trial.source.format, "c3d");
    EXPECT_EQ(r->trial.source.detail, "MIPS float");
    std::vector<std::byte> tiny { std::byte { 2 } };
    EXPECT_EQ(c3d().sniff(tiny), 0);
}

TEST(C3dReader, ProgressIsReportedAndCanCancel)
{
    const auto bytes = slurp(kDir / "16_07.c3d");
    std::vector<double> seen;
    ReadOptions o;
    o.progress = [&](double p) {
        seen.push_back(p);
        return true;
    };
    ASSERT_TRUE(c3d().read(bytes, "16_07.c3d", o).ok());
    ASSERT_GE(seen.size(), 2u);
    EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
    EXPECT_DOUBLE_EQ(seen.back(), 1.0);
    ReadOptions cancel;
    cancel.progress = [](double) { return false; };
    const auto r = c3d().read(bytes, "16_07.c3d", cancel);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, ErrorCode::Cancelled);
}

TEST(C3dReader, ThreeMissingSampleConventionsAllReadAsMissing)
{
    // Negative residual, x=y=z=0 with residual 0, and NaN coordinates with residual 0.
    const Trial t = makeHelix(10, 3);
    std::vector<std::byte> bytes;
    ASSERT_TRUE(c3d().write(t, bytes, {}).ok());
    const std::size_t dataStart =
        (static_cast<std::size_t>(static_cast<unsigned>(bytes[16]) | (static_cast<unsigned>(bytes[17]) << 8)) - 1)
        * 512;
    const std::size_t frameBytes = 3 * 16;
    auto putFloat = [&](std::size_t at, float v) { std::memcpy(bytes.data() + at, &v, 4); };
    putFloat(dataStart + 2 * frameBytes + 0 * 16, std::numeric_limits<float>::quiet_NaN());
    putFloat(dataStart + 2 * frameBytes + 0 * 16 + 12, 0.0f);
    for (int a = 0; a < 4; ++a)
        putFloat(dataStart + 3 * frameBytes + 1 * 16 + 4 * static_cast<std::size_t>(a), 0.0f);
    putFloat(dataStart + 4 * frameBytes + 2 * 16 + 12, -1.0f); // coordinates left as they were
    const auto r = c3d().read(bytes, "conventions.c3d", {});
    ASSERT_TRUE(r.ok()) << r.error().describe();
    const auto& m = r->trial.markers;
    EXPECT_FALSE(m[0].traj.isValid(2));
    EXPECT_FALSE(m[1].traj.isValid(3));
    EXPECT_FALSE(m[2].traj.isValid(4));
    EXPECT_EQ(m[0].traj.validCount() + m[1].traj.validCount() + m[2].traj.validCount(), 27u);
    EXPECT_EQ(m[0].traj.x[2], 0.0); // NaN is not kept
    EXPECT_LT(m[2].traj.residual[4], 0.0f);
}
