// SPDX-License-Identifier: GPL-3.0-or-later
// The editor's crash-recovery journal: edits put back bit for bit, damaged files refused.
#include "trial_builders.h"

#include <trajfill/io/recovery_journal.h>

#include <cstring>
#include <gtest/gtest.h>

using namespace trajfill;

namespace {

/// Two markers with residuals; frames 20-29 of M1 missing.
Trial source()
{
    Trial t = test::makeTrial(
        100, { "M1", "M2" },
        [](std::size_t m, std::size_t i) {
            const double s = static_cast<double>(i) * 0.1 + static_cast<double>(m);
            return std::array<double, 3> { std::sin(s) * 100.0 / 3.0, std::cos(s) * 7.1, s };
        },
        100.0, true);
    t.source.path = "/data/walk.c3d";
    for (std::size_t i = 0; i < 100; ++i)
        t.markers[1].traj.residual[i] = 0.25f * static_cast<float>(i % 7);
    test::punch(t, 0, 20, 30);
    FillRecord r;
    r.marker = "M2";
    r.range = { 1, 2 };
    r.method = "linear";
    t.fills.push_back(r); // a record the file already had
    return t;
}

bool sameSamples(const Trial& a, const Trial& b)
{
    for (std::size_t m = 0; m < a.markers.size(); ++m) {
        const Trajectory& p = a.markers[m].traj;
        const Trajectory& q = b.markers[m].traj;
        if (std::memcmp(p.x.data(), q.x.data(), p.x.size() * sizeof(double)) != 0
            || std::memcmp(p.y.data(), q.y.data(), p.y.size() * sizeof(double)) != 0
            || std::memcmp(p.z.data(), q.z.data(), p.z.size() * sizeof(double)) != 0 || p.valid != q.valid
            || std::memcmp(p.residual.data(), q.residual.data(), p.residual.size() * sizeof(float)) != 0)
            return false;
    }
    return true;
}

/// `edited` = source plus a fill of M1 20-29 and a deletion of M2 50-54, with their ranges.
Trial edited(std::vector<std::pair<std::size_t, FrameRange>>& touched)
{
    Trial t = source();
    std::vector<double> x, y, z;
    for (int i = 0; i < 10; ++i) {
        x.push_back(1.0 / (3.0 + i));
        y.push_back(-2.5e-7 * i);
        z.push_back(1e10 + i);
    }
    TrajectoryPatch fill = TrajectoryPatch::filled(0, { 20, 30 }, x, y, z);
    FillRecord r;
    r.marker = "M1";
    r.range = { 20, 30 };
    r.method = "auto";
    r.params["test-gaps"] = "20";
    r.note = "auto chose pca (0.41 mm)";
    r.estimatedErrorMm = 0.41;
    r.estimateTests = 12;
    fill.records.push_back(r);
    fill.swapWith(t);
    touched.push_back({ 0, { 20, 30 } });
    for (std::int64_t f = 50; f < 55; ++f)
        t.markers[1].traj.clear(f);
    touched.push_back({ 1, { 50, 55 } });
    touched.push_back({ 1, { 53, 58 } }); // overlapping ranges are merged
    return t;
}

} // namespace

TEST(RecoveryJournal, PutsTheEditsBackBitForBit)
{
    std::vector<std::pair<std::size_t, FrameRange>> touched;
    const Trial after = edited(touched);
    RecoveryJournal j = makeRecoveryJournal(after, touched);
    ASSERT_EQ(j.patches.size(), 2u);
    EXPECT_EQ(j.patches[1].range.begin, 50);
    EXPECT_EQ(j.patches[1].range.end, 58);
    j.sourceSize = 12345;
    j.sourceModified = 1700000000123456789;

    const auto bytes = encodeRecoveryJournal(j);
    auto back = decodeRecoveryJournal(bytes, "walk.trajfill-recovery");
    ASSERT_TRUE(back) << back.error().describe();
    EXPECT_EQ(back->sourcePath, "/data/walk.c3d");
    EXPECT_EQ(back->sourceSize, 12345u);
    EXPECT_EQ(back->sourceModified, 1700000000123456789);

    Trial reread = source(); // the file read again after the crash
    ASSERT_FALSE(sameSamples(reread, after));
    ASSERT_EQ(recoveryMismatch(*back, reread), "");
    for (TrajectoryPatch& p : recoveryPatches(*back, reread))
        p.swapWith(reread);
    EXPECT_TRUE(sameSamples(reread, after));
    ASSERT_EQ(reread.fills.size(), 2u);
    EXPECT_EQ(reread.fills[1].note, "auto chose pca (0.41 mm)");
    EXPECT_EQ(reread.fills[1].params.at("test-gaps"), "20");
    EXPECT_EQ(reread.fills[1].estimateTests, 12);
}

TEST(RecoveryJournal, RefusesAnotherTrial)
{
    std::vector<std::pair<std::size_t, FrameRange>> touched;
    const RecoveryJournal j = makeRecoveryJournal(edited(touched), touched);
    Trial other = source();
    other.markers[1].label = "M3";
    EXPECT_NE(recoveryMismatch(j, other).find("'M3'"), std::string::npos);
    Trial shorter = source();
    for (Marker& m : shorter.markers)
        m.traj.resize(90);
    EXPECT_NE(recoveryMismatch(j, shorter).find("90 frames"), std::string::npos);
}

TEST(RecoveryJournal, RefusesTornAndForgedFiles)
{
    std::vector<std::pair<std::size_t, FrameRange>> touched;
    const auto bytes = encodeRecoveryJournal(makeRecoveryJournal(edited(touched), touched));
    // Every proper prefix (a write torn by the crash) is refused, never read as fewer edits.
    for (std::size_t n = 0; n < bytes.size(); n += 7) {
        auto r = decodeRecoveryJournal(std::span(bytes).first(n), "torn");
        EXPECT_FALSE(r) << n;
    }
    // A flipped byte breaks the checksum.
    auto flipped = bytes;
    flipped[flipped.size() / 2] ^= std::byte { 1 };
    auto r = decodeRecoveryJournal(flipped, "flipped");
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("flipped: "), std::string::npos);
    // A huge count with a valid checksum is refused before allocating.
    Trial t = source();
    RecoveryJournal j = makeRecoveryJournal(t, {});
    j.labels.clear();
    auto forged = encodeRecoveryJournal(j);
    // The label count follows magic(18) + version(4) + path(8 + 14) + size, mtime, writtenAt, frames (32).
    const std::size_t at = 18 + 4 + 8 + t.source.path.size() + 32;
    const std::uint64_t huge = 1ull << 60;
    std::memcpy(forged.data() + at, &huge, 8);
    forged.resize(forged.size() - 8);
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (const std::byte b : forged) {
        h ^= static_cast<std::uint64_t>(b);
        h *= 0x100000001b3ull;
    }
    forged.resize(forged.size() + 8);
    std::memcpy(forged.data() + forged.size() - 8, &h, 8);
    auto big = decodeRecoveryJournal(forged, "forged");
    ASSERT_FALSE(big);
    EXPECT_NE(big.error().message.find("does not fit"), std::string::npos) << big.error().message;
}
