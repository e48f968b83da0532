// SPDX-License-Identifier: GPL-3.0-or-later
// Shared checks of the C3D tests: a trial against ezc3d's facts, and a write-back round trip
// (samples, analog, events, parameter section order and values).
#pragma once

#include "mini_json.h"

#include <trajfill/io/formats.h>
#include <trajfill/model/compare.h>
#include <trajfill/model/roles.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <gtest/gtest.h>
#include <map>
#include <set>
#include <string>

namespace trajfill::test {

/// A test name gtest accepts for a file name ("Eb015pi.c3d" -> "Eb015pi_c3d").
struct FileParamName
{
    template <class Info>
    std::string operator()(const Info& info) const
    {
        std::string n = info.param;
        for (auto& c : n)
            if (!std::isalnum(static_cast<unsigned char>(c)))
                c = '_';
        return n;
    }
};

/// Keep the first n frames of every marker and the analog samples that go with them.
inline void keepFirstFrames(Trial& t, std::size_t n)
{
    for (auto& m : t.markers) {
        auto& tr = m.traj;
        tr.x.resize(n);
        tr.y.resize(n);
        tr.z.resize(n);
        tr.valid.resize(n);
        tr.residual.resize(n);
        tr.cameraMask.resize(n);
    }
    for (auto& ch : t.analog.channels)
        ch.resize(n * static_cast<std::size_t>(std::max(0, t.analog.samplesPerFrame)));
}

/// Whether the C3D reader treats an exactly 0,0,0 sample with a valid residual as missing: for
/// physical markers (and unlabelled trajectories) by their names and the POINT model-output lists,
/// as assignPointRoles gives roles before it looks at samples; model outputs and computed points
/// keep such a sample valid.
inline std::vector<bool> zeroIsMissingByName(const Trial& t)
{
    Trial probe;
    probe.markers.resize(t.markers.size());
    for (std::size_t m = 0; m < t.markers.size(); ++m)
        probe.markers[m].label = t.markers[m].label;
    if (t.c3d) {
        probe.c3d = C3dMeta {};
        probe.c3d->items = t.c3d->items;
    }
    assignPointRoles(probe);
    std::vector<bool> out;
    for (const auto& mk : probe.markers)
        out.push_back(mk.role == PointRole::Marker || mk.role == PointRole::Unlabeled);
    return out;
}

inline void checkAgainstFacts(const Trial& t, const Json& f, const std::string& who, double coordTol)
{
    ASSERT_EQ(t.markers.size(), static_cast<std::size_t>(f["points"].num)) << who;
    EXPECT_EQ(t.frameCount(), static_cast<std::size_t>(f["frames"].num)) << who;
    // ezc3d reports a header first frame of 0 as 1.
    const auto ff = static_cast<std::int64_t>(f["first_frame"].num);
    EXPECT_TRUE(t.firstFrame == ff || (t.firstFrame == 0 && ff == 1))
        << who << " first frame " << t.firstFrame << " vs " << ff;
    // ezc3d reports POINT:RATE; a file with POINT:RATE 0 (analog-only) gets the header's rate from us.
    const double rate = f["frame_rate"].num;
    if (rate > 0) {
        EXPECT_NEAR(t.frameRate, rate, 1e-3 * std::max(1.0, rate)) << who;
    }
    // ezc3d lists every POINT:LABELS entry, also those beyond POINT:USED.
    // A file may also name fewer points than it holds (sample27: 11 labels, 12 points); those
    // get a name from us.
    const Json& labels = f["labels"];
    for (std::size_t m = 0; m < t.markers.size() && m < labels.size(); ++m)
        EXPECT_EQ(t.markers[m].label, labels[m].str) << who << " point " << m;
    // We read ezc3d's "valid but exactly 0,0,0" samples as missing too for physical markers; for
    // model outputs and computed points they stay valid, as for ezc3d.
    const Json& invalid = f["invalid"];
    const Json& zero = f["valid_zero"];
    const auto zeroMissing = zeroIsMissingByName(t);
    for (std::size_t m = 0; m < t.markers.size(); ++m) {
        const auto missing = t.frameCount() - t.markers[m].traj.validCount();
        EXPECT_EQ(missing, static_cast<std::size_t>(invalid[m].num + (zeroMissing[m] ? zero[m].num : 0.0)))
            << who << " point " << t.markers[m].label;
    }
    const Json& sf = f["sample_frames"];
    for (const auto& [fk, rows] : sf.obj) {
        const auto fi = static_cast<std::size_t>(std::stoul(fk));
        ASSERT_LT(fi, t.frameCount()) << who;
        for (std::size_t m = 0; m < rows.size() && m < t.markers.size(); ++m) {
            const Trajectory& tr = t.markers[m].traj;
            const Json& v = rows[m];
            // 0,0,0 at 4 decimals: exactly zero (missing for us) or merely tiny (valid for us).
            const bool zeroed = !v.isNull() && v[0].num == 0 && v[1].num == 0 && v[2].num == 0;
            if (v.isNull()) {
                EXPECT_FALSE(tr.isValid(static_cast<std::int64_t>(fi)))
                    << who << " " << t.markers[m].label << " frame " << fi;
                continue;
            }
            if (zeroed && !tr.isValid(static_cast<std::int64_t>(fi)))
                continue;
            ASSERT_TRUE(tr.isValid(static_cast<std::int64_t>(fi)))
                << who << " " << t.markers[m].label << " frame " << fi;
            const double xyz[3] = { tr.x[fi], tr.y[fi], tr.z[fi] };
            for (int a = 0; a < 3; ++a)
                EXPECT_NEAR(xyz[a], v[static_cast<std::size_t>(a)].num, coordTol + 1e-6 * std::fabs(xyz[a]))
                    << who << " " << t.markers[m].label << " frame " << fi << " axis " << a;
        }
    }
}

inline std::size_t trajfillStrings(const C3dMeta::Item& it)
{
    return it.dims.size() >= 2 ? it.dims[1] : (it.dims.empty() ? 0 : 1);
}

inline const C3dMeta::Item* findItem(const C3dMeta& meta, const std::string& group, const std::string& name)
{
    int g = 0;
    for (const auto& it : meta.items)
        if (it.isGroup && it.name == group)
            g = it.groupId;
    for (const auto& it : meta.items)
        if (!it.isGroup && it.groupId == g && it.name == name)
            return &it;
    return nullptr;
}

inline int findGroupIdForTest(const C3dMeta& meta, const std::string& group)
{
    for (const auto& it : meta.items)
        if (it.isGroup && it.name == group)
            return it.groupId;
    return 0;
}

inline unsigned intelU16(const C3dMeta::Item* it)
{
    if (!it || it->data.size() < 2)
        return 0;
    return static_cast<unsigned>(it->data[0] | (it->data[1] << 8));
}

inline std::string itemKey(const C3dMeta& meta, const C3dMeta::Item& it)
{
    std::string group;
    for (const auto& g : meta.items)
        if (g.isGroup && g.groupId == it.groupId)
            group = g.name;
    return it.isGroup ? group : group + ":" + it.name;
}

/// Every parameter of the source is in the written file, in the same order, with the same value,
/// except those a write is expected to change; added ones are only standard bookkeeping.
inline void compareParameterSections(const C3dMeta& before, const C3dMeta& after, const std::string& who)
{
    const std::set<std::string> mayChange = { "POINT:SCALE", "POINT:DATA_START" };
    const std::set<std::string> mayAdd = { "POINT", "ANALOG", "EVENT", "TRIAL", "POINT:USED", "POINT:SCALE",
        "POINT:RATE", "POINT:DATA_START", "POINT:FRAMES", "POINT:LABELS", "POINT:UNITS", "ANALOG:USED", "ANALOG:RATE" };
    std::map<std::string, int> seenBefore, seenAfter;
    std::map<std::string, std::size_t> posAfter;
    for (std::size_t i = 0; i < after.items.size(); ++i) {
        const std::string k = itemKey(after, after.items[i]);
        posAfter[k + "#" + std::to_string(seenAfter[k]++)] = i;
    }
    std::size_t last = 0;
    for (const auto& it : before.items) {
        const std::string k = itemKey(before, it);
        const std::string kk = k + "#" + std::to_string(seenBefore[k]++);
        const auto found = posAfter.find(kk);
        if (found == posAfter.end()) {
            ADD_FAILURE() << who << ": " << k << " was lost";
            continue;
        }
        EXPECT_GE(found->second, last) << who << ": " << k << " moved";
        last = found->second;
        const auto& o = after.items[found->second];
        EXPECT_EQ(it.description, o.description) << who << ": " << k;
        EXPECT_EQ(it.locked, o.locked) << who << ": " << k;
        if (mayChange.count(k))
            continue;
        // A count the reader corrected (it warned) is written as read.
        if ((k == "POINT:FRAMES" || k == "POINT:USED") && !o.data.empty())
            continue;
        // Points the file left unnamed got a name from the reader.
        if (k == "POINT:LABELS"
            && trajfillStrings(it) < static_cast<std::size_t>(intelU16(findItem(before, "POINT", "USED"))))
            continue;
        EXPECT_EQ(it.type, o.type) << who << ": " << k;
        EXPECT_EQ(it.dims, o.dims) << who << ": " << k;
        EXPECT_EQ(it.data, o.data) << who << ": " << k;
    }
    for (const auto& [k, n] : seenAfter) {
        if (seenBefore[k] < n) {
            EXPECT_TRUE(mayAdd.count(k)) << who << ": " << k << " was added";
        }
    }
}

/// Write, read back, compare; `back` receives the trial read back.
inline void roundTrip(const Trial& t, const std::string& who, Trial* back = nullptr)
{
    const TrialFormat* c3d = builtinFormats().find("c3d");
    std::vector<std::byte> bytes;
    auto st = c3d->write(t, bytes, {});
    ASSERT_TRUE(st.ok()) << who << ": " << st.error().describe();
    auto again = c3d->read(bytes, who + " (written back)", {});
    ASSERT_TRUE(again.ok()) << who << ": " << again.error().describe();
    CompareOptions o;
    o.absTolerance = 1e-4; // float storage of the coordinates
    o.relTolerance = 1e-6;
    o.compareParameters = false; // below, allowing for parameters that occur twice in a group
    const auto report = compareTrials(t, again->trial, o);
    EXPECT_TRUE(report.same()) << who << ": " << report.summary();
    ASSERT_TRUE(again->trial.c3d.has_value());
    compareParameterSections(*t.c3d, *again->trial.c3d, who);
    // Analog bytes: bit for bit for float files; int16 files come back as the same integers in float.
    const C3dMeta& a = *t.c3d;
    const C3dMeta& b = *again->trial.c3d;
    EXPECT_EQ(a.analogChannels, b.analogChannels) << who;
    if (a.analogWordSize == 4) {
        EXPECT_TRUE(a.analogRaw == b.analogRaw) << who << ": analog bytes differ";
    }
    if (a.analogWordSize == 2) {
        ASSERT_EQ(b.analogWordSize, 4) << who;
        ASSERT_EQ(b.analogRaw.size(), a.analogRaw.size() * 2) << who;
        std::size_t differ = 0;
        for (std::size_t i = 0; i + 1 < a.analogRaw.size(); i += 2) {
            const auto u = static_cast<std::uint16_t>(a.analogRaw[i] | (a.analogRaw[i + 1] << 8));
            float f;
            std::memcpy(&f, b.analogRaw.data() + 2 * i, 4);
            if (f != static_cast<float>(static_cast<std::int16_t>(u)) && f != static_cast<float>(u))
                ++differ;
        }
        EXPECT_EQ(differ, 0u) << who << ": int16 analog samples not kept exactly";
    }
    if (back)
        *back = std::move(again->trial);
}

} // namespace trajfill::test
