// SPDX-License-Identifier: GPL-3.0-or-later
// The repair edits (trajfill/edit): each applies, undoes bit for bit through TrajectoryPatch::swapWith (or its
// structural undo), refuses what it cannot do with a reason, and survives a C3D write and read of a real sample.
#include "../c3d/c3d_test_helpers.h"
#include "trial_builders.h"

#include <trajfill/edit/edits.h>
#include <trajfill/io/formats.h>
#include <trajfill/model/compare.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <gtest/gtest.h>
#include <random>

using namespace trajfill;
using namespace trajfill::edit;

namespace {

Trial readSample(const std::string& name)
{
    auto r = readTrialFile(std::string(TRAJFILL_SAMPLES_DIR) + "/" + name);
    EXPECT_TRUE(r.ok()) << name << ": " << (r ? "" : r.error().describe());
    return r ? std::move(r->trial) : Trial {};
}

Trial c3dRoundTrip(const Trial& t)
{
    std::vector<std::byte> bytes;
    const auto st = builtinFormats().find("c3d")->write(t, bytes, {});
    EXPECT_TRUE(st.ok()) << (st ? "" : st.error().describe());
    auto r = readTrialBytes(bytes, "edited.c3d");
    EXPECT_TRUE(r.ok()) << (r ? "" : r.error().describe());
    return r ? std::move(r->trial) : Trial {};
}

/// Every sample, residual and camera mask bit for bit, and the records.
void expectIdentical(const Trial& a, const Trial& b, const std::string& who)
{
    CompareOptions o; // zero tolerances
    const auto report = compareTrials(a, b, o);
    EXPECT_TRUE(report.same()) << who << ": " << report.summary();
    ASSERT_EQ(a.markers.size(), b.markers.size()) << who;
    for (std::size_t m = 0; m < a.markers.size(); ++m) {
        const Trajectory& x = a.markers[m].traj;
        const Trajectory& y = b.markers[m].traj;
        EXPECT_TRUE(x.x == y.x && x.y == y.y && x.z == y.z && x.valid == y.valid) << who << ": marker " << m;
        EXPECT_TRUE(x.residual == y.residual) << who << ": residuals of marker " << m;
        EXPECT_TRUE(x.cameraMask == y.cameraMask) << who << ": camera masks of marker " << m;
    }
    EXPECT_EQ(a.fills.size(), b.fills.size()) << who;
}

void apply(Trial& t, std::vector<TrajectoryPatch>& patches)
{
    for (auto& p : patches)
        p.swapWith(t);
}

void undo(Trial& t, std::vector<TrajectoryPatch>& patches)
{
    for (auto it = patches.rbegin(); it != patches.rend(); ++it)
        it->swapWith(t);
}

std::size_t markerNamed(const Trial& t, const std::string& name)
{
    const int m = t.findMarkerByName(name);
    EXPECT_GE(m, 0) << name;
    return static_cast<std::size_t>(std::max(0, m));
}

/// A 200-frame helix of 3 markers numbered from file frame 101, with residuals and camera masks.
Trial helix()
{
    Trial t = test::makeHelix(200, 3);
    t.firstFrame = 101;
    for (std::size_t m = 0; m < t.markers.size(); ++m) {
        Trajectory& tr = t.markers[m].traj;
        tr.residual.assign(200, 0.0f);
        tr.cameraMask.assign(200, 0);
        for (std::size_t f = 0; f < 200; ++f) {
            tr.residual[f] = 0.5f + 0.01f * static_cast<float>(f + m);
            tr.cameraMask[f] = static_cast<std::uint8_t>((f + m) & 0x7F);
        }
    }
    return t;
}

/// The strings of a C3D CHAR parameter (dims[0] wide), trailing blanks trimmed.
std::vector<std::string> charList(const C3dMeta::Item* it)
{
    std::vector<std::string> out;
    if (!it || it->dims.empty() || it->dims[0] == 0)
        return out;
    const std::size_t w = it->dims[0];
    for (std::size_t off = 0; off + w <= it->data.size(); off += w) {
        std::string s(reinterpret_cast<const char*>(it->data.data() + off), w);
        while (!s.empty() && (s.back() == ' ' || s.back() == '\0'))
            s.pop_back();
        out.push_back(s);
    }
    return out;
}

/// The records of a two-marker edit: one per marker, each naming the other under its key.
void expectPairRecords(const Trial& t, const std::string& method, const std::string& a, const std::string& keyA,
    const std::string& b, const std::string& keyB)
{
    ASSERT_EQ(t.fills.size(), 2u);
    EXPECT_EQ(t.fills[0].method, method);
    EXPECT_EQ(t.fills[0].marker, a);
    EXPECT_EQ(t.fills[0].params.at(keyA), b);
    EXPECT_EQ(t.fills[1].method, method);
    EXPECT_EQ(t.fills[1].marker, b);
    EXPECT_EQ(t.fills[1].params.at(keyB), a);
}

} // namespace

TEST(Edit, DeleteRangeMakesAGapAndUndoesBitForBit)
{
    Trial t = helix();
    const Trial before = t;
    auto r = deleteRange(t, 1, { 50, 60 });
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r->size(), 1u);
    apply(t, *r);
    const Trajectory& tr = t.markers[1].traj;
    for (std::int64_t f = 0; f < 200; ++f) {
        EXPECT_EQ(tr.isValid(f), f < 50 || f >= 60) << f;
        if (f >= 50 && f < 60) {
            EXPECT_EQ(tr.residual[static_cast<std::size_t>(f)], -1.0f);
            EXPECT_EQ(tr.x[static_cast<std::size_t>(f)], 0.0);
        }
    }
    EXPECT_EQ(t.markers[0].traj.validCount(), 200u);
    ASSERT_EQ(t.fills.size(), 1u);
    EXPECT_EQ(t.fills[0].method, "edit-delete");
    EXPECT_EQ(t.fills[0].marker, "M2");
    EXPECT_EQ(t.fills[0].range, (FrameRange { 50, 60 }));
    EXPECT_TRUE(isEditRecord(t.fills[0]));
    undo(t, *r);
    expectIdentical(before, t, "undone delete");
    apply(t, *r); // redo
    EXPECT_EQ(t.markers[1].traj.validCount(), 190u);
}

TEST(Edit, SampleEditsRefuseBadMarkersAndRanges)
{
    const Trial t = helix();
    const auto msg = [](const auto& r) { return r.ok() ? std::string("(ok)") : r.error().message; };
    EXPECT_NE(msg(deleteRange(t, 3, { 0, 10 })).find("out of range"), std::string::npos);
    EXPECT_NE(msg(deleteRange(t, 0, { 10, 10 })).find("empty"), std::string::npos);
    EXPECT_NE(msg(deleteRange(t, 0, { 10, 5 })).find("empty"), std::string::npos);
    // Out of the trial: said in the file's numbering (frames 101-300).
    const std::string out = msg(deleteRange(t, 0, { 190, 210 }));
    EXPECT_NE(out.find("frames 291-310"), std::string::npos) << out;
    EXPECT_NE(out.find("101-300"), std::string::npos) << out;
    EXPECT_FALSE(deleteRange(t, 0, { -1, 5 }).ok());
    EXPECT_FALSE(swapRange(t, 0, 0, { 0, 10 }).ok());
    EXPECT_FALSE(swapRange(t, 0, 7, { 0, 10 }).ok());
    EXPECT_FALSE(swapRange(t, 0, 1, { 0, 201 }).ok());
    EXPECT_FALSE(assignRange(t, 1, 1, { 0, 10 }).ok());
    EXPECT_FALSE(assignRange(t, 1, 9, { 0, 10 }).ok());
    EXPECT_FALSE(smoothRange(t, 5, { 0, 10 }, {}).ok());
    EXPECT_FALSE(smoothRange(t, 0, { 0, 0 }, {}).ok());
    EXPECT_EQ(deleteRange(t, 3, { 0, 10 }).error().code, ErrorCode::InvalidArgument);
}

TEST(Edit, SwapRangeExchangesTwoMarkersAndUndoesBitForBit)
{
    Trial t = helix();
    test::punch(t, 0, 30, 35); // a gap in one of them moves with its samples
    const Trial before = t;
    auto r = swapRange(t, 0, 2, { 20, 80 });
    ASSERT_TRUE(r.ok()) << r.error().message;
    apply(t, *r);
    for (std::size_t f = 0; f < 200; ++f) {
        const bool in = f >= 20 && f < 80;
        const auto& a = before.markers[in ? 2 : 0].traj;
        const auto& b = before.markers[in ? 0 : 2].traj;
        EXPECT_EQ(t.markers[0].traj.x[f], a.x[f]) << f;
        EXPECT_EQ(t.markers[0].traj.valid[f], a.valid[f]) << f;
        EXPECT_EQ(t.markers[0].traj.residual[f], a.residual[f]) << f;
        EXPECT_EQ(t.markers[0].traj.cameraMask[f], a.cameraMask[f]) << f;
        EXPECT_EQ(t.markers[2].traj.z[f], b.z[f]) << f;
        EXPECT_EQ(t.markers[2].traj.valid[f], b.valid[f]) << f;
    }
    EXPECT_FALSE(t.markers[2].traj.isValid(32));
    expectPairRecords(t, "edit-swap", "M1", "with", "M3", "with");
    undo(t, *r);
    expectIdentical(before, t, "undone swap");
}

TEST(Edit, AssignRangeMovesAFragmentOntoAGap)
{
    Trial t = helix();
    // M2 has a gap at 100-140 (file 201-240); M3 holds "its" samples there, as an unlabelled fragment would.
    test::punch(t, 1, 100, 140);
    const Trial before = t;
    auto r = assignRange(t, 2, 1, { 100, 140 });
    ASSERT_TRUE(r.ok()) << r.error().message;
    apply(t, *r);
    for (std::size_t f = 100; f < 140; ++f) {
        EXPECT_TRUE(t.markers[1].traj.valid[f]);
        EXPECT_EQ(t.markers[1].traj.x[f], before.markers[2].traj.x[f]);
        EXPECT_EQ(t.markers[1].traj.residual[f], before.markers[2].traj.residual[f]);
        EXPECT_FALSE(t.markers[2].traj.valid[f]);
    }
    EXPECT_EQ(t.markers[2].traj.validCount(), 160u);
    expectPairRecords(t, "edit-assign", "M2", "from", "M3", "to");
    undo(t, *r);
    expectIdentical(before, t, "undone assign");

    // Onto frames where the target has samples: refused, naming the first such frame in the file's numbering.
    const auto bad = assignRange(t, 2, 1, { 95, 140 });
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().message.find("frame 196"), std::string::npos) << bad.error().message;
    // Nothing to assign.
    Trial empty = helix();
    test::punch(empty, 0, 10, 20);
    test::punch(empty, 2, 10, 20);
    const auto none = assignRange(empty, 2, 0, { 10, 20 });
    ASSERT_FALSE(none.ok());
    EXPECT_NE(none.error().message.find("no sample"), std::string::npos) << none.error().message;
}

TEST(Edit, SmoothRangeChangesOnlyTheRangeAndLeavesShortRuns)
{
    Trial t = helix();
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 1.0);
    Trial clean = t;
    for (auto& m : t.markers)
        for (std::size_t f = 0; f < 200; ++f) {
            m.traj.x[f] += noise(rng);
            m.traj.y[f] += noise(rng);
            m.traj.z[f] += noise(rng);
        }
    test::punch(t, 0, 150, 160); // runs in [40, 170): 40-149 (110 samples), 160-169 (10: left as measured)
    const Trial before = t;
    auto r = smoothRange(t, 0, { 40, 170 }, { 4, 6.0 });
    ASSERT_TRUE(r.ok()) << r.error().message;
    apply(t, *r);
    const Trajectory& s = t.markers[0].traj;
    const Trajectory& o = before.markers[0].traj;
    double errBefore = 0.0, errAfter = 0.0;
    for (std::size_t f = 0; f < 200; ++f) {
        const bool filtered = f >= 40 && f < 150;
        if (!filtered) {
            EXPECT_EQ(s.x[f], o.x[f]) << f;
            EXPECT_EQ(s.y[f], o.y[f]) << f;
            EXPECT_EQ(s.z[f], o.z[f]) << f;
        } else {
            EXPECT_NE(s.x[f], o.x[f]) << f;
        }
        EXPECT_EQ(s.valid[f], o.valid[f]) << f;
        EXPECT_EQ(s.residual[f], o.residual[f]) << f;
        if (filtered && f >= 60 && f < 130) {
            errBefore += std::pow(o.x[f] - clean.markers[0].traj.x[f], 2);
            errAfter += std::pow(s.x[f] - clean.markers[0].traj.x[f], 2);
        }
    }
    EXPECT_LT(errAfter, 0.5 * errBefore); // the noise (1 mm, white) is mostly above 6 Hz at 100 Hz
    ASSERT_EQ(t.fills.size(), 1u);
    EXPECT_EQ(t.fills[0].method, "edit-smooth");
    EXPECT_EQ(t.fills[0].params.at("order"), "4");
    EXPECT_EQ(t.fills[0].params.at("cutoff_hz"), "6");
    EXPECT_NE(t.fills[0].note.find("1 run shorter than 12"), std::string::npos) << t.fills[0].note;
    undo(t, *r);
    expectIdentical(before, t, "undone smooth");

    // Only short runs: refused, saying why; bad filter parameters: refused.
    const auto shortOnly = smoothRange(before, 0, { 158, 170 }, { 4, 6.0 });
    ASSERT_FALSE(shortOnly.ok());
    EXPECT_NE(shortOnly.error().message.find("at least 12"), std::string::npos) << shortOnly.error().message;
    EXPECT_FALSE(smoothRange(before, 0, { 0, 100 }, { 5, 6.0 }).ok());
    EXPECT_FALSE(smoothRange(before, 0, { 0, 100 }, { 4, 60.0 }).ok());
}

TEST(Edit, RenameMarkerKeepsRecordsAndUndoes)
{
    Trial t = helix();
    FillRecord fill;
    fill.marker = "M2";
    fill.range = { 5, 9 };
    fill.method = "linear";
    t.fills.push_back(fill);
    const Trial before = t;
    ASSERT_TRUE(renameMarker(t, 1, "LANK").ok());
    EXPECT_EQ(t.markers[1].label, "LANK");
    EXPECT_EQ(t.fills[0].marker, "LANK"); // the fill follows its marker
    ASSERT_EQ(t.fills.size(), 2u);
    EXPECT_EQ(t.fills[1].method, "edit-rename");
    EXPECT_EQ(t.fills[1].params.at("from"), "M2");
    // The undo (renaming back) takes back its record.
    ASSERT_TRUE(renameMarker(t, 1, "M2").ok());
    expectIdentical(before, t, "undone rename");

    EXPECT_FALSE(renameMarker(t, 1, "").ok());
    const auto dup = renameMarker(t, 1, "M3");
    ASSERT_FALSE(dup.ok());
    EXPECT_NE(dup.error().message.find("M3"), std::string::npos);
    EXPECT_FALSE(renameMarker(t, 3, "X").ok());
    EXPECT_TRUE(renameMarker(t, 1, "M2").ok()); // its own label: nothing to do
    EXPECT_EQ(t.fills.size(), 1u);
}

TEST(Edit, DeleteMarkerAndInsertMarkerUndo)
{
    Trial t = helix();
    const Trial before = t;
    auto removed = deleteMarker(t, 1);
    ASSERT_TRUE(removed.ok());
    EXPECT_EQ(removed->label, "M2");
    ASSERT_EQ(t.markers.size(), 2u);
    EXPECT_EQ(t.markers[1].label, "M3");
    ASSERT_EQ(t.fills.size(), 1u);
    EXPECT_EQ(t.fills[0].method, "edit-delete-marker");
    insertMarker(t, 1, std::move(*removed));
    expectIdentical(before, t, "undone marker deletion");
    EXPECT_FALSE(deleteMarker(t, 3).ok());
    // The last point: the trial keeps its frame count.
    Trial one = test::makeHelix(40, 1);
    ASSERT_TRUE(deleteMarker(one, 0).ok());
    EXPECT_EQ(one.frameCount(), 40u);
}

// A real Vicon file: deleting a physical marker in the middle, a model output named in POINT:ANGLES and the last
// point leaves POINT:USED, LABELS, DESCRIPTIONS and the model-output lists consistent in the C3D written.
TEST(Edit, DeleteMarkerKeepsTheC3dPointParametersConsistent)
{
    Trial t = readSample("PiG_Motion-FlatFoot-Hole.c3d");
    ASSERT_TRUE(t.c3d.has_value());
    const auto angles = charList(test::findItem(*t.c3d, "POINT", "ANGLES"));
    ASSERT_FALSE(angles.empty());
    const std::string angle = angles.front();
    const std::string lank = t.markers[markerNamed(t, "LANK")].label;
    const std::string last = t.markers.back().label;
    const std::size_t n0 = t.markers.size();
    for (const std::string& label : { lank, angle, last }) {
        const int m = t.findMarker(label);
        ASSERT_GE(m, 0) << label;
        ASSERT_TRUE(deleteMarker(t, static_cast<std::size_t>(m)).ok()) << label;
    }
    ASSERT_EQ(t.markers.size(), n0 - 3);
    const Trial back = c3dRoundTrip(t);
    ASSERT_EQ(back.markers.size(), n0 - 3);
    for (std::size_t m = 0; m < back.markers.size(); ++m) {
        EXPECT_EQ(back.markers[m].label, t.markers[m].label) << m;
        EXPECT_EQ(back.markers[m].description, t.markers[m].description) << m;
        EXPECT_EQ(back.markers[m].role, t.markers[m].role) << back.markers[m].label;
        EXPECT_TRUE(back.markers[m].traj.valid == t.markers[m].traj.valid) << back.markers[m].label;
    }
    ASSERT_TRUE(back.c3d.has_value());
    EXPECT_EQ(test::intelU16(test::findItem(*back.c3d, "POINT", "USED")), n0 - 3);
    const auto labels = charList(test::findItem(*back.c3d, "POINT", "LABELS"));
    EXPECT_EQ(labels.size(), n0 - 3); // the deleted last point is not left beyond POINT:USED
    const auto descriptions = charList(test::findItem(*back.c3d, "POINT", "DESCRIPTIONS"));
    EXPECT_EQ(descriptions.size(), n0 - 3);
    for (const auto& gone : { lank, angle, last }) {
        EXPECT_EQ(std::count(labels.begin(), labels.end(), gone), 0) << gone;
        const auto a = charList(test::findItem(*back.c3d, "POINT", "ANGLES"));
        EXPECT_EQ(std::count(a.begin(), a.end(), gone), 0) << gone;
    }
    EXPECT_EQ(charList(test::findItem(*back.c3d, "POINT", "ANGLES")).size(), angles.size() - 1);
    // deleteMarkerForUndo / restoreMarker: the trial as read, parameters included.
    Trial again = readSample("PiG_Motion-FlatFoot-Hole.c3d");
    const Trial original = again;
    auto d = deleteMarkerForUndo(again, static_cast<std::size_t>(again.findMarker(angle)));
    ASSERT_TRUE(d.ok());
    EXPECT_NE(again.c3d->items.size(), 0u);
    restoreMarker(again, std::move(*d));
    expectIdentical(original, again, "restored marker");
    EXPECT_TRUE(compareTrials(original, again).same());
    const Trial againBack = c3dRoundTrip(again);
    EXPECT_EQ(charList(test::findItem(*againBack.c3d, "POINT", "ANGLES")), angles);
    // The analog data and events are untouched.
    EXPECT_TRUE(back.c3d->analogRaw == t.c3d->analogRaw);
    EXPECT_EQ(back.events.size(), t.events.size());
}

// Crop a real C3D (Vicon PiG: 320 frames from 143, 38 analog channels at 10 samples per frame, 10 events), write
// it, read it back and compare with the original's slice.
TEST(Edit, CropRealC3dKeepsTheSliceOfMarkersAnalogAndEvents)
{
    const Trial orig = readSample("PiG_Motion-FlatFoot-Hole.c3d");
    ASSERT_EQ(orig.firstFrame, 143);
    Trial t = orig;
    const FrameRange keep { orig.toIndex(200), orig.toIndex(381) }; // file frames 200-380
    ASSERT_TRUE(cropTrial(t, keep).ok());
    EXPECT_EQ(t.firstFrame, 200);
    EXPECT_EQ(t.frameCount(), 181u);
    const Trial back = c3dRoundTrip(t);
    EXPECT_EQ(back.firstFrame, 200);
    ASSERT_EQ(back.frameCount(), 181u);
    ASSERT_EQ(back.markers.size(), orig.markers.size());
    for (std::size_t m = 0; m < orig.markers.size(); ++m) {
        const Trajectory& o = orig.markers[m].traj;
        const Trajectory& b = back.markers[m].traj;
        for (std::size_t i = 0; i < 181; ++i) {
            const std::size_t f = i + static_cast<std::size_t>(keep.begin);
            ASSERT_EQ(b.valid[i], o.valid[f]) << orig.markers[m].label << " frame " << orig.toFileFrame(f);
            if (o.valid[f]) {
                ASSERT_EQ(b.x[i], o.x[f]) << orig.markers[m].label; // float file: exact
                ASSERT_EQ(b.y[i], o.y[f]);
                ASSERT_EQ(b.z[i], o.z[f]);
            }
        }
    }
    // Analog: the same samples of the same frames, and the raw words bit for bit.
    const auto spf = static_cast<std::size_t>(orig.analog.samplesPerFrame);
    ASSERT_EQ(spf, 10u);
    ASSERT_EQ(back.analog.channelCount(), orig.analog.channelCount());
    for (std::size_t c = 0; c < orig.analog.channelCount(); ++c) {
        const auto& o = orig.analog.channels[c];
        const std::vector<float> slice(o.begin() + static_cast<std::ptrdiff_t>(keep.begin * 10),
            o.begin() + static_cast<std::ptrdiff_t>(keep.end * 10));
        EXPECT_TRUE(back.analog.channels[c] == slice) << orig.analog.labels[c];
    }
    const std::size_t word = static_cast<std::size_t>(orig.c3d->analogWordSize * orig.c3d->analogChannels) * spf;
    const std::vector<std::uint8_t> rawSlice(
        orig.c3d->analogRaw.begin() + static_cast<std::ptrdiff_t>(keep.begin * word),
        orig.c3d->analogRaw.begin() + static_cast<std::ptrdiff_t>(keep.end * word));
    EXPECT_TRUE(back.c3d->analogRaw == rawSlice);
    // Events: those inside the kept frames, at the same file frame (event times count from the file's frame 1).
    std::vector<Event> inside;
    for (const Event& e : orig.events) {
        const double frame = e.time * orig.frameRate + 1.0;
        if (frame >= 199.5 && frame < 380.5)
            inside.push_back(e);
    }
    ASSERT_FALSE(inside.empty());
    ASSERT_LT(inside.size(), orig.events.size()); // some were outside
    ASSERT_EQ(back.events.size(), inside.size());
    for (std::size_t i = 0; i < inside.size(); ++i) {
        EXPECT_EQ(back.events[i].label, inside[i].label);
        EXPECT_EQ(back.events[i].context, inside[i].context);
        EXPECT_NEAR(back.events[i].time, inside[i].time, 1e-5);
    }
    // The crop's own record.
    ASSERT_FALSE(back.fills.empty());
    EXPECT_EQ(back.fills.back().method, "edit-crop");
    EXPECT_EQ(back.fills.back().params.at("first"), "200");
    EXPECT_EQ(back.fills.back().params.at("last"), "380");
    EXPECT_EQ(back.fills.back().range, (FrameRange { 0, 181 }));
}

// walkingOptiTrack: DEC int16, from frame 0, no analog.
TEST(Edit, CropInt16C3dFromFrameZero)
{
    const Trial orig = readSample("walkingOptiTrack.c3d");
    ASSERT_EQ(orig.firstFrame, 0);
    Trial t = orig;
    ASSERT_TRUE(cropTrial(t, { 1000, 2000 }).ok());
    const Trial back = c3dRoundTrip(t);
    EXPECT_EQ(back.firstFrame, 1000);
    ASSERT_EQ(back.frameCount(), 1000u);
    for (std::size_t m = 0; m < orig.markers.size(); ++m)
        for (std::size_t i = 0; i < 1000; ++i) {
            ASSERT_EQ(back.markers[m].traj.valid[i], orig.markers[m].traj.valid[1000 + i]);
            if (back.markers[m].traj.valid[i]) {
                ASSERT_NEAR(back.markers[m].traj.x[i], orig.markers[m].traj.x[1000 + i], 1e-4);
            }
        }
}

TEST(Edit, CropClipsAndShiftsRecordsAndRefusesEmptyRanges)
{
    Trial t = helix();
    t.analog.rate = 200.0;
    t.analog.samplesPerFrame = 2;
    t.analog.labels = { "F" };
    t.analog.units = { "N" };
    t.analog.channels = { std::vector<float>(400) };
    for (std::size_t i = 0; i < 400; ++i)
        t.analog.channels[0][i] = static_cast<float>(i);
    for (const auto& [marker, range] : { std::pair { "M1", FrameRange { 10, 30 } },
             std::pair { "M2", FrameRange { 45, 70 } }, std::pair { "M3", FrameRange { 150, 160 } } }) {
        FillRecord r;
        r.marker = marker;
        r.range = range;
        r.method = "linear";
        t.fills.push_back(r);
    }
    Event e;
    e.label = "Foot Strike";
    e.time = (150.0 - 1.0) / 100.0; // file frame 150 = index 49
    t.events.push_back(e);
    e.time = (110.0 - 1.0) / 100.0; // file frame 110 = index 9: cropped away
    t.events.push_back(e);

    EXPECT_FALSE(cropTrial(t, { 50, 50 }).ok());
    EXPECT_FALSE(cropTrial(t, { 150, 250 }).ok());
    const auto msg = cropTrial(t, { -5, 10 });
    ASSERT_FALSE(msg.ok());
    EXPECT_NE(msg.error().message.find("crop"), std::string::npos);

    ASSERT_TRUE(cropTrial(t, { 20, 120 }).ok());
    EXPECT_EQ(t.firstFrame, 121);
    EXPECT_EQ(t.frameCount(), 100u);
    ASSERT_EQ(t.fills.size(), 3u); // M3's record was outside; the crop's own added
    EXPECT_EQ(t.fills[0].range, (FrameRange { 0, 10 }));
    EXPECT_EQ(t.fills[1].range, (FrameRange { 25, 50 }));
    EXPECT_EQ(t.fills[2].method, "edit-crop");
    ASSERT_EQ(t.events.size(), 1u);
    EXPECT_DOUBLE_EQ(t.events[0].time, 1.49); // the same file frame, 150
    ASSERT_EQ(t.analog.channels[0].size(), 200u);
    EXPECT_EQ(t.analog.channels[0][0], 40.0f);
    EXPECT_EQ(t.markers[0].traj.residual.size(), 100u);
    EXPECT_EQ(t.markers[2].traj.cameraMask.size(), 100u);
    EXPECT_EQ(t.markers[1].traj.x[0], helix().markers[1].traj.x[20]);
}

// Edits on a real sample, written to C3D and read back: the samples and the TRAJFILL records survive, and a
// deleted range reads back missing (its edit record does not make it a filled range).
TEST(Edit, EditRecordsSurviveAC3dWriteAndRead)
{
    Trial t = readSample("PiG_Motion-FlatFoot-Hole.c3d");
    const std::size_t lank = markerNamed(t, "LANK"), rank = markerNamed(t, "RANK"), lasi = markerNamed(t, "LASI");
    const std::size_t lbhd = markerNamed(t, "LBHD");
    const Trial before = t;
    std::vector<std::vector<TrajectoryPatch>> done;
    auto step = [&](Result<std::vector<TrajectoryPatch>> r) {
        ASSERT_TRUE(r.ok()) << r.error().message;
        apply(t, *r);
        done.push_back(std::move(*r));
    };
    step(deleteRange(t, lank, { 100, 110 }));
    step(swapRange(t, lank, rank, { 200, 240 }));
    step(smoothRange(t, lasi, { 0, 320 }, { 4, 6.0 }));
    step(assignRange(t, lbhd, lank, { 100, 110 }));
    const Trial edited = t;
    const Trial back = c3dRoundTrip(t);
    ASSERT_EQ(back.fills.size(), edited.fills.size());
    for (std::size_t i = 0; i < back.fills.size(); ++i) {
        EXPECT_EQ(back.fills[i].method, edited.fills[i].method) << i;
        EXPECT_EQ(back.fills[i].marker, edited.fills[i].marker) << i;
        EXPECT_EQ(back.fills[i].range, edited.fills[i].range) << i;
        EXPECT_EQ(back.fills[i].params, edited.fills[i].params) << i;
        EXPECT_EQ(back.fills[i].note, edited.fills[i].note) << i;
        EXPECT_TRUE(isEditRecord(back.fills[i]));
    }
    EXPECT_EQ(back.fills[0].method, "edit-delete");
    EXPECT_EQ(back.fills[0].range, (FrameRange { 100, 110 }));
    CompareOptions o;
    o.compareParameters = false;
    o.absTolerance = 1e-4; // the smoothed samples are stored as 32-bit floats
    o.relTolerance = 1e-6;
    const auto report = compareTrials(edited, back, o);
    EXPECT_TRUE(report.same()) << report.summary();
    // LBHD is missing where its samples went to LANK; a deleted range with an edit-delete record reads back
    // missing, residual -1.
    for (std::size_t f = 100; f < 110; ++f) {
        EXPECT_FALSE(back.markers[lbhd].traj.valid[f]);
        EXPECT_EQ(back.markers[lbhd].traj.residual[f], -1.0f);
    }
    Trial onlyDelete = before;
    auto d = deleteRange(onlyDelete, rank, { 10, 20 });
    ASSERT_TRUE(d.ok());
    apply(onlyDelete, *d);
    const Trial b2 = c3dRoundTrip(onlyDelete);
    for (std::size_t f = 10; f < 20; ++f) {
        EXPECT_FALSE(b2.markers[rank].traj.valid[f]) << f;
        EXPECT_EQ(b2.markers[rank].traj.residual[f], -1.0f) << f;
    }
    EXPECT_TRUE(b2.markers[rank].traj.valid[9]);
    EXPECT_TRUE(b2.markers[rank].traj.valid[20]);
    // A rename, written and read back: the new label, its record, and the marker's earlier records follow it.
    Trial renamed = edited;
    ASSERT_TRUE(renameMarker(renamed, lank, "L_ANKLE").ok());
    const Trial b3 = c3dRoundTrip(renamed);
    EXPECT_LT(b3.findMarker("LANK"), 0);
    ASSERT_EQ(b3.findMarker("L_ANKLE"), static_cast<int>(lank));
    ASSERT_EQ(b3.fills.size(), edited.fills.size() + 1);
    EXPECT_EQ(b3.fills[0].marker, "L_ANKLE"); // the edit-delete of LANK
    EXPECT_EQ(b3.fills.back().method, "edit-rename");
    EXPECT_EQ(b3.fills.back().params.at("from"), "LANK");
    EXPECT_TRUE(b3.markers[lank].traj.valid == edited.markers[lank].traj.valid);
    // Undo all in reverse order: the trial read from the sample, bit for bit.
    for (auto it = done.rbegin(); it != done.rend(); ++it)
        undo(t, *it);
    expectIdentical(before, t, "all edits undone");
}

namespace {

class CropRealFile : public ::testing::TestWithParam<std::string>
{
};

Trial readAny(const std::string& name)
{
    const std::string p = name.find('/') == std::string::npos
        ? std::string(TRAJFILL_TEST_DATA_DIR) + "/c3d/" + name
        : std::string(TRAJFILL_SAMPLES_DIR) + "/" + name.substr(2);
    auto r = readTrialFile(p);
    EXPECT_TRUE(r.ok()) << p << ": " << (r ? "" : r.error().describe());
    return r ? std::move(r->trial) : Trial {};
}

} // namespace

// Committed real C3D files (int16 and float, Intel, DEC and MIPS, header events and EVENT groups, an analog-only file,
// a first frame of 0, 12 and 33) cropped to their middle half, written and read back: the original's slice.
TEST_P(CropRealFile, WrittenAndReadBackIsTheOriginalsSlice)
{
    const Trial orig = readAny(GetParam());
    const auto n = static_cast<std::int64_t>(orig.frameCount());
    ASSERT_GT(n, 8);
    const FrameRange keep { n / 4, 3 * n / 4 };
    Trial t = orig;
    ASSERT_TRUE(cropTrial(t, keep).ok());
    const Trial back = c3dRoundTrip(t);
    EXPECT_EQ(back.firstFrame, orig.firstFrame + keep.begin);
    ASSERT_EQ(back.frameCount(), static_cast<std::size_t>(keep.size()));
    ASSERT_EQ(back.markers.size(), orig.markers.size());
    for (std::size_t m = 0; m < orig.markers.size(); ++m) {
        const Trajectory& o = orig.markers[m].traj;
        const Trajectory& b = back.markers[m].traj;
        for (std::size_t i = 0; i < b.frameCount(); ++i) {
            const std::size_t f = i + static_cast<std::size_t>(keep.begin);
            ASSERT_EQ(b.valid[i], o.valid[f]) << orig.markers[m].label << " frame " << orig.toFileFrame(f);
            if (o.valid[f]) {
                ASSERT_NEAR(b.x[i], o.x[f], 1e-4 + 1e-6 * std::fabs(o.x[f])) << orig.markers[m].label;
                ASSERT_NEAR(b.z[i], o.z[f], 1e-4 + 1e-6 * std::fabs(o.z[f])) << orig.markers[m].label;
            }
        }
    }
    const auto spf = static_cast<std::size_t>(std::max(0, orig.analog.samplesPerFrame));
    ASSERT_EQ(back.analog.channelCount(), orig.analog.channelCount());
    for (std::size_t c = 0; c < orig.analog.channelCount(); ++c) {
        const auto& o = orig.analog.channels[c];
        const std::vector<float> slice(
            o.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(keep.begin) * spf),
            o.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(keep.end) * spf));
        EXPECT_TRUE(back.analog.channels[c] == slice) << orig.analog.labels[c];
    }
    std::size_t inside = 0;
    for (const Event& e : orig.events) {
        const double frame = e.time * orig.frameRate + 1.0;
        if (frame >= static_cast<double>(back.firstFrame) - 0.5
            && frame < static_cast<double>(back.firstFrame + keep.size()) - 0.5) {
            ASSERT_LT(inside, back.events.size());
            EXPECT_EQ(back.events[inside].label, e.label);
            EXPECT_NEAR(back.events[inside].time, e.time, 1e-5);
            ++inside;
        }
    }
    EXPECT_EQ(back.events.size(), inside);
}

INSTANTIATE_TEST_SUITE_P(Committed, CropRealFile,
    ::testing::Values("Eb015pi.c3d", "Eb015sr.c3d", "Eb015vi.c3d", "pc_int.c3d", "dec_real.c3d", "gait-raw.c3d",
        "kyowadengyo.c3d", "emgwl.c3d", "16_07.c3d", "s/561xxa01_anonym.C3D"),
    test::FileParamName {});

// Deleting every point a model-output list names leaves the list empty, and the file still reads.
TEST(Edit, DeletingEveryPointOfAModelOutputList)
{
    Trial t = readSample("PiG_Motion-FlatFoot-Hole.c3d");
    const auto forces = charList(test::findItem(*t.c3d, "POINT", "FORCES"));
    ASSERT_FALSE(forces.empty());
    for (const auto& label : forces) {
        const int m = t.findMarker(label);
        ASSERT_GE(m, 0) << label;
        ASSERT_TRUE(deleteMarker(t, static_cast<std::size_t>(m)).ok());
    }
    const Trial back = c3dRoundTrip(t);
    ASSERT_EQ(back.markers.size(), t.markers.size());
    EXPECT_TRUE(charList(test::findItem(*back.c3d, "POINT", "FORCES")).empty());
    for (std::size_t m = 0; m < t.markers.size(); ++m)
        EXPECT_EQ(back.markers[m].role, t.markers[m].role) << t.markers[m].label;
}

// CMU's 16_07 names its 330 points in POINT:LABELS and LABELS2: deleting one in the first list keeps both lists
// right.
TEST(Edit, DeleteMarkerKeepsLabels2Consistent)
{
    Trial t = readAny("16_07.c3d");
    ASSERT_GT(t.markers.size(), 255u);
    const std::string gone = t.markers[10].label;
    ASSERT_TRUE(deleteMarker(t, 10).ok());
    const Trial back = c3dRoundTrip(t);
    ASSERT_EQ(back.markers.size(), t.markers.size());
    for (std::size_t m = 0; m < t.markers.size(); ++m)
        ASSERT_EQ(back.markers[m].label, t.markers[m].label) << m;
    EXPECT_LT(back.findMarker(gone), 0);
    const auto l1 = charList(test::findItem(*back.c3d, "POINT", "LABELS"));
    const auto l2 = charList(test::findItem(*back.c3d, "POINT", "LABELS2"));
    EXPECT_EQ(l1.size() + l2.size(), t.markers.size());
}

// Every C3D of the shared data set (../shared/data, 85 files from eight sources): cropped to its middle half and,
// separately, with two points deleted (the middle one and the last), written and read back as what was kept.
TEST(Edit, EveryC3dOfTheSharedDataCropsAndDeletesPointsCleanly)
{
    namespace fs = std::filesystem;
    if (!fs::exists(TRAJFILL_SHARED_DATA_DIR))
        GTEST_SKIP() << "shared data folder " << TRAJFILL_SHARED_DATA_DIR << " is not on this machine";
    std::vector<fs::path> files;
    for (const auto& e : fs::recursive_directory_iterator(TRAJFILL_SHARED_DATA_DIR)) {
        std::string ext = e.path().extension().string();
        for (char& c : ext)
            c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        if (e.is_regular_file() && ext == ".c3d")
            files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    std::size_t cropped = 0, deleted = 0;
    for (const fs::path& p : files) {
        auto r = readTrialFile(p.string());
        if (!r)
            continue; // the damaged files of the set
        const Trial& orig = r->trial;
        const std::string who = p.lexically_relative(TRAJFILL_SHARED_DATA_DIR).string();
        const auto n = static_cast<std::int64_t>(orig.frameCount());
        if (n >= 8) {
            Trial t = orig;
            const FrameRange keep { n / 4, 3 * n / 4 };
            ASSERT_TRUE(cropTrial(t, keep).ok()) << who;
            const Trial back = c3dRoundTrip(t);
            EXPECT_EQ(back.firstFrame, orig.firstFrame + keep.begin) << who;
            ASSERT_EQ(back.frameCount(), static_cast<std::size_t>(keep.size())) << who;
            ASSERT_EQ(back.markers.size(), orig.markers.size()) << who;
            for (std::size_t m = 0; m < orig.markers.size(); ++m)
                for (std::size_t i = 0; i < back.frameCount(); ++i) {
                    const std::size_t f = i + static_cast<std::size_t>(keep.begin);
                    ASSERT_EQ(back.markers[m].traj.valid[i], orig.markers[m].traj.valid[f]) << who;
                }
            const auto spf = static_cast<std::size_t>(std::max(0, orig.analog.samplesPerFrame));
            ASSERT_EQ(back.analog.channelCount(), orig.analog.channelCount()) << who;
            for (std::size_t c = 0; c < orig.analog.channelCount(); ++c) {
                const auto& o = orig.analog.channels[c];
                if (o.size() != static_cast<std::size_t>(n) * spf)
                    continue;
                const std::vector<float> slice(o.begin() + keep.begin * static_cast<std::ptrdiff_t>(spf),
                    o.begin() + keep.end * static_cast<std::ptrdiff_t>(spf));
                EXPECT_TRUE(back.analog.channels[c] == slice) << who << " " << orig.analog.labels[c];
            }
            ++cropped;
        }
        if (orig.markers.size() >= 2) {
            Trial t = orig;
            ASSERT_TRUE(deleteMarker(t, t.markers.size() / 2).ok()) << who;
            ASSERT_TRUE(deleteMarker(t, t.markers.size() - 1).ok()) << who;
            const Trial back = c3dRoundTrip(t);
            ASSERT_EQ(back.markers.size(), t.markers.size()) << who;
            for (std::size_t m = 0; m < t.markers.size(); ++m) {
                EXPECT_EQ(back.markers[m].label, t.markers[m].label) << who;
                EXPECT_EQ(back.markers[m].description, t.markers[m].description) << who;
                EXPECT_EQ(back.markers[m].role, t.markers[m].role) << who << " " << t.markers[m].label;
            }
            ++deleted;
        }
    }
    EXPECT_GE(cropped, 80u); // measured: 85 of the 87 files read (two are damaged beyond reading)
    EXPECT_GE(deleted, 80u); // measured: 83 have two points or more
}

TEST(Edit, CropKeepsATextFilesTimeColumnWithItsFrames)
{
    Trial t = test::makeHelix(10, 1);
    t.text = TextMeta {};
    t.text->format = "trc";
    for (int i = 0; i < 10; ++i)
        t.text->times.push_back(100.0 + 0.5 * i);
    ASSERT_TRUE(cropTrial(t, { 3, 7 }).ok());
    EXPECT_EQ(t.text->times, (std::vector<double> { 101.5, 102.0, 102.5, 103.0 }));
    // Times already out of step with the frames are dropped rather than shifted wrongly.
    t.text->times.push_back(1.0);
    ASSERT_TRUE(cropTrial(t, { 1, 3 }).ok());
    EXPECT_TRUE(t.text->times.empty());
}
