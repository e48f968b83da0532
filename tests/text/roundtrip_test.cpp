// SPDX-License-Identifier: GPL-3.0-or-later
// Round trips through each text writer and reader: samples equal within the printed precision,
// missing stays missing, labels / rate / first frame kept.
#include "text_test_util.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace trajfill;
using namespace trajfill::test;

namespace {

/// A trial with awkward content: gaps at the start, middle and end, a never-seen marker,
/// negative and small values, a first frame that is not 1.
Trial awkwardTrial()
{
    Trial t = makeTrial(
        120, { "LASI", "R.Knee", "*12", "never" },
        [](std::size_t m, std::size_t i) {
            const double s = static_cast<double>(i) * 0.07;
            return std::array<double, 3> { 1234.5678 * std::sin(s) + static_cast<double>(m),
                -0.00123 * static_cast<double>(i), 98765.4321 + std::cos(s) };
        },
        120.0);
    t.firstFrame = 148;
    punch(t, 0, 0, 5);
    punch(t, 1, 40, 57);
    punch(t, 2, 110, 120);
    punch(t, 3, 0, 120);
    return t;
}

void expectSameTrial(const Trial& a, const Trial& b, double relTol, const std::string& what)
{
    ASSERT_NO_FATAL_FAILURE(expectSameLayout(a, b, what));
    for (std::size_t m = 0; m < a.markers.size(); ++m) {
        EXPECT_EQ(a.markers[m].label, b.markers[m].label) << what;
        const Trajectory& p = a.markers[m].traj;
        const Trajectory& q = b.markers[m].traj;
        for (std::size_t i = 0; i < p.frameCount(); ++i) {
            ASSERT_EQ(p.valid[i], q.valid[i]) << what << " marker " << m << " frame " << i;
            if (!p.valid[i])
                continue;
            const double* pa[3] = { &p.x[i], &p.y[i], &p.z[i] };
            const double* qa[3] = { &q.x[i], &q.y[i], &q.z[i] };
            for (int k = 0; k < 3; ++k) {
                const double tol = relTol * std::max(1.0, std::fabs(*pa[k]));
                ASSERT_NEAR(*pa[k], *qa[k], relTol == 0 ? 0.0 : tol)
                    << what << " marker " << m << " frame " << i << " axis " << k;
            }
        }
    }
}

} // namespace

TEST(TextRoundTrip, TrcIsExact)
{
    const Trial t = awkwardTrial();
    const std::string s = writeAs("trc", t);
    auto r = readAs("trc", s);
    ASSERT_TRUE(r.ok()) << r.error().describe();
    expectSameTrial(t, r->trial, 0.0, "trc");
    EXPECT_EQ(r->trial.units, "mm");
    EXPECT_TRUE(r->warnings.empty()) << r->warnings.front();
}

TEST(TextRoundTrip, MokkaEachSeparatorBothMissingStyles)
{
    Trial t = awkwardTrial();
    Event e;
    e.context = "Right";
    e.label = "Foot Off";
    e.time = 1.5;
    t.events.push_back(e);
    for (const WriteOptions& o : separatorAndMissingStyles({ ",", ";", "\t", " ", "|", "::" })) {
        const std::string what = "mokka sep '" + o.separator + (o.missing == MissingStyle::Zero ? "' zero" : "' empty");
        const std::string s = writeAs("mokka", t, o);
        auto r = readAs("mokka", s);
        ASSERT_TRUE(r.ok()) << what << ": " << r.error().describe();
        // 6 significant digits: relative error below 5e-6.
        expectSameTrial(t, r->trial, 5e-6, what);
        ASSERT_EQ(r->trial.events.size(), 1u) << what;
        EXPECT_EQ(r->trial.events[0].context, "Right") << what;
        EXPECT_EQ(r->trial.events[0].label, "Foot Off") << what;
        EXPECT_DOUBLE_EQ(r->trial.events[0].time, 1.5) << what;
    }
}

TEST(TextRoundTrip, MokkaHigherPrecisionIsCloser)
{
    const Trial t = awkwardTrial();
    WriteOptions o;
    o.precision = 12;
    auto r = readAs("mokka", writeAs("mokka", t, o));
    ASSERT_TRUE(r.ok());
    expectSameTrial(t, r->trial, 5e-12, "mokka precision 12");
}

TEST(TextRoundTrip, MokkaAnalogBlock)
{
    Trial t = makeHelix(10, 2, 100.0);
    t.analog.rate = 1000.0;
    t.analog.samplesPerFrame = 10;
    t.analog.labels = { "EMG1", "Fz" };
    t.analog.units = { "V", "N" };
    t.analog.channels.assign(2, {});
    for (int k = 0; k < 100; ++k) {
        t.analog.channels[0].push_back(0.001f * static_cast<float>(k));
        t.analog.channels[1].push_back(-500.25f + static_cast<float>(k));
    }
    auto r = readAs("mokka", writeAs("mokka", t));
    ASSERT_TRUE(r.ok()) << r.error().describe();
    const AnalogData& a = r->trial.analog;
    ASSERT_EQ(a.channelCount(), 2u);
    EXPECT_EQ(a.labels, t.analog.labels);
    EXPECT_EQ(a.units, t.analog.units);
    EXPECT_DOUBLE_EQ(a.rate, 1000.0);
    EXPECT_EQ(a.samplesPerFrame, 10);
    ASSERT_EQ(a.channels[1].size(), 100u);
    for (int k = 0; k < 100; ++k) {
        EXPECT_NEAR(a.channels[0][k], t.analog.channels[0][k], 1e-6);
        EXPECT_NEAR(a.channels[1][k], t.analog.channels[1][k], 1e-3);
    }
}

TEST(TextRoundTrip, CsvIsExactForEachSeparatorAndMissingStyle)
{
    const Trial t = awkwardTrial();
    for (const WriteOptions& o : separatorAndMissingStyles({ ",", ";", "\t" })) {
        auto r = readAs("csv", writeAs("csv", t, o));
        ASSERT_TRUE(r.ok()) << r.error().describe();
        expectSameTrial(t, r->trial, 0.0, "csv sep '" + o.separator + "'");
    }
}

TEST(TextRoundTrip, RealTrcFileThroughEveryWriter)
{
    auto src = readTrialFile(textFixture("Res16bits.trc"));
    ASSERT_TRUE(src.ok()) << src.error().describe();
    const Trial& t = src->trial;
    auto trc = readAs("trc", writeAs("trc", t));
    ASSERT_TRUE(trc.ok());
    expectSameTrial(t, trc->trial, 0.0, "Res16bits -> trc");
    auto mk = readAs("mokka", writeAs("mokka", t));
    ASSERT_TRUE(mk.ok());
    expectSameTrial(t, mk->trial, 5e-6, "Res16bits -> mokka");
    auto csv = readAs("csv", writeAs("csv", t));
    ASSERT_TRUE(csv.ok());
    expectSameTrial(t, csv->trial, 0.0, "Res16bits -> csv");
}

TEST(TextRoundTrip, ThroughFilesOnDisk)
{
    const Trial t = awkwardTrial();
    const std::string dir = ::testing::TempDir();
    for (const char* name : { "rt.trc", "rt.txt", "rt.csv" }) {
        const std::string path = dir + "/trajfill-text-" + name;
        ASSERT_TRUE(writeTrialFile(t, path).ok()) << path;
        auto r = readTrialFile(path);
        ASSERT_TRUE(r.ok()) << r.error().describe();
        // .txt and .csv are written as Mokka text (writerForPath) and must be detected as such.
        EXPECT_EQ(r->trial.source.format, std::string(name) == "rt.trc" ? "trc" : "mokka") << name;
        expectSameTrial(t, r->trial, 5e-6, name);
        std::remove(path.c_str());
    }
}

TEST(TextProgress, EveryReaderReportsProgressAndHonoursCancel)
{
    const Trial big = makeHelix(30000, 12);
    std::vector<std::pair<std::string, std::string>> inputs;
    for (const char* id : { "trc", "mokka", "csv" })
        inputs.emplace_back(id, writeAs(id, big));
    // A Nexus CSV of the same size, built from the CSV text (its rows are frame,time,x,y,z...).
    std::string nexus = "TRAJECTORIES\n100,Hz\n,";
    for (std::size_t m = 0; m < big.markers.size(); ++m)
        nexus += ",M" + std::to_string(m + 1) + ",,";
    nexus += "\nField #,Time";
    for (std::size_t m = 0; m < big.markers.size(); ++m)
        nexus += ",X,Y,Z";
    inputs.emplace_back("nexus-csv", nexus + "\n" + inputs.back().second.substr(inputs.back().second.find('\n') + 1));
    for (const auto& [id, text] : inputs) {
        ASSERT_GT(text.size(), 2u << 20) << id;
        auto r = readWithProgressThenCancel(id, text, "big");
        ASSERT_TRUE(r.ok()) << id;
        EXPECT_EQ(r->trial.frameCount(), 30000u) << id;
    }
}
