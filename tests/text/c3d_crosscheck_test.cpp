// SPDX-License-Identifier: GPL-3.0-or-later
// Text formats against the C3D reader: a real C3D written as TRC / Mokka text / CSV and read back
// keeps markers, gaps, events and analog data; the Nexus CSV export of a trial equals its C3D twin.
#include "text_test_util.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace trajfill;
using namespace trajfill::test;

namespace {

Trial readC3d(const std::string& path)
{
    auto r = readTrialFile(path);
    if (!r.ok()) {
        ADD_FAILURE() << r.error().describe();
        return {};
    }
    EXPECT_EQ(r->trial.source.format, "c3d");
    return std::move(r->trial);
}

/// Compare samples; `mokkaZeros` = a valid sample at exactly 0,0,0 is expected back as missing
/// (Mokka's missing-sample convention); `digits` = significant digits printed (0 = float exact);
/// `absTol` covers writers that print tiny values with few digits (Nexus: 6.22E-14).
void expectSameSamples(
    const Trial& a, const Trial& b, int digits, bool mokkaZeros, const std::string& what, double absTol = 0.0)
{
    ASSERT_NO_FATAL_FAILURE(expectSameLayout(a, b, what));
    const double rel = digits == 0 ? 0.0 : 0.5 * std::pow(10.0, 1 - digits);
    std::size_t compared = 0;
    for (std::size_t m = 0; m < a.markers.size(); ++m) {
        EXPECT_EQ(a.markers[m].label, b.markers[m].label) << what;
        const Trajectory& p = a.markers[m].traj;
        const Trajectory& q = b.markers[m].traj;
        for (std::size_t i = 0; i < p.frameCount(); ++i) {
            const bool zero = p.x[i] == 0 && p.y[i] == 0 && p.z[i] == 0;
            const bool expectValid = p.valid[i] && !(mokkaZeros && zero);
            ASSERT_EQ(expectValid, q.valid[i] != 0) << what << " " << a.markers[m].label << " frame " << i;
            if (!expectValid)
                continue;
            const double pv[3] = { p.x[i], p.y[i], p.z[i] }, qv[3] = { q.x[i], q.y[i], q.z[i] };
            for (int k = 0; k < 3; ++k) {
                if (digits == 0)
                    ASSERT_EQ(static_cast<float>(pv[k]), static_cast<float>(qv[k]))
                        << what << " " << a.markers[m].label;
                else
                    ASSERT_NEAR(pv[k], qv[k], rel * std::fabs(pv[k]) + absTol + 1e-300)
                        << what << " " << a.markers[m].label;
            }
            ++compared;
        }
    }
    EXPECT_GT(compared, 0u) << what;
}

} // namespace

TEST(TextC3dCrossCheck, PigWalkThroughTrcIsFloatExact)
{
    const Trial c3d = readC3d(std::string(TRAJFILL_SAMPLES_DIR) + "/PiG_Motion-FlatFoot-Hole.c3d");
    ASSERT_FALSE(c3d.markers.empty());
    ASSERT_EQ(c3d.firstFrame, 143); // resources/samples/PROVENANCE.md: 320 frames from frame 143
    auto r = readAs("trc", writeAs("trc", c3d));
    ASSERT_TRUE(r.ok()) << r.error().describe();
    expectSameSamples(c3d, r->trial, 0, false, "c3d -> trc");
    EXPECT_EQ(r->trial.units, c3d.units);
}

TEST(TextC3dCrossCheck, PigWalkThroughMokkaKeepsEventsAndAnalog)
{
    const Trial c3d = readC3d(std::string(TRAJFILL_SAMPLES_DIR) + "/PiG_Motion-FlatFoot-Hole.c3d");
    ASSERT_FALSE(c3d.markers.empty());
    WriteOptions o;
    o.missing = MissingStyle::Zero;
    auto r = readAs("mokka", writeAs("mokka", c3d, o));
    ASSERT_TRUE(r.ok()) << r.error().describe();
    expectSameSamples(c3d, r->trial, 6, true, "c3d -> mokka");
    // 10 gait events (resources/samples/PROVENANCE.md).
    ASSERT_EQ(c3d.events.size(), 10u);
    ASSERT_EQ(r->trial.events.size(), c3d.events.size());
    for (const auto& e : c3d.events) {
        const bool found = std::any_of(r->trial.events.begin(), r->trial.events.end(), [&](const Event& f) {
            return f.label == e.label && f.context == e.context
                && std::fabs(f.time - e.time) <= 5e-6 * std::fabs(e.time);
        });
        EXPECT_TRUE(found) << e.context << " " << e.label << " at " << e.time;
    }
    // 38 analog channels at 1000 Hz.
    const AnalogData& a = c3d.analog;
    const AnalogData& b = r->trial.analog;
    ASSERT_EQ(a.channelCount(), 38u);
    ASSERT_EQ(b.channelCount(), a.channelCount());
    EXPECT_EQ(b.labels, a.labels);
    EXPECT_DOUBLE_EQ(b.rate, a.rate);
    EXPECT_EQ(b.samplesPerFrame, a.samplesPerFrame);
    // 6 significant digits, then stored as float again: 5e-6 relative plus the float's own rounding.
    for (std::size_t c = 0; c < a.channelCount(); ++c) {
        ASSERT_EQ(b.channels[c].size(), a.channels[c].size()) << a.labels[c];
        for (std::size_t k = 0; k < a.channels[c].size(); ++k)
            ASSERT_NEAR(b.channels[c][k], a.channels[c][k], 6e-6 * std::fabs(a.channels[c][k]) + 1e-30) << a.labels[c];
    }
}

TEST(TextC3dCrossCheck, GappyTrialWithSpacedLabelsThroughEveryTextWriter)
{
    // 34 markers with labels like "r asis", 982 missing samples (resources/samples/PROVENANCE.md).
    const Trial c3d = readC3d(std::string(TRAJFILL_SAMPLES_DIR) + "/561xxa01_anonym.C3D");
    ASSERT_EQ(c3d.markers.size(), 34u);
    ASSERT_EQ(missingSamples(c3d), 982u);
    auto trc = readAs("trc", writeAs("trc", c3d));
    ASSERT_TRUE(trc.ok()) << trc.error().describe();
    expectSameSamples(c3d, trc->trial, 0, false, "c3d -> trc");
    for (const WriteOptions& o : separatorAndMissingStyles({ ",", "\t", " " })) {
        auto mk = readAs("mokka", writeAs("mokka", c3d, o));
        ASSERT_TRUE(mk.ok()) << mk.error().describe();
        expectSameSamples(c3d, mk->trial, 6, true, "c3d -> mokka '" + o.separator + "'");
    }
    auto csv = readAs("csv", writeAs("csv", c3d));
    ASSERT_TRUE(csv.ok()) << csv.error().describe();
    expectSameSamples(c3d, csv->trial, 0, false, "c3d -> csv");
}

TEST(TextC3dCrossCheck, NexusCsvEqualsItsC3dTwin)
{
    if (!haveShared())
        GTEST_SKIP() << "shared data not present at " << TRAJFILL_SHARED_DATA_DIR;
    const Trial c3d = readC3d(sharedData("pycgm-sampledata/Sample_Static.c3d"));
    auto csv = readTrialFile(sharedData("pycgm-sampledata/Sample_Static.csv"));
    ASSERT_TRUE(csv.ok()) << csv.error().describe();
    const Trial& t = csv->trial;
    // Nexus wrote the same labels (no subject prefix in either) and the same numbers to ~7 digits.
    expectSameSamples(c3d, t, 7, false, "Sample_Static csv vs c3d", 1e-6);
}
