// SPDX-License-Identifier: GPL-3.0-or-later
// Every C3D under the shared data folder against what an independent reader (ezc3d 1.5.9) saw
// in it (facts-ezc3d.json), then written back by us and read again. Skips when the folder is absent.
#include "../c3d/mini_json.h"

#include <trajfill/io/formats.h>
#include <trajfill/model/compare.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace fs = std::filesystem;
using namespace trajfill;
using trajfill::test::Json;

namespace {

const fs::path kShared = TRAJFILL_SHARED_DATA_DIR;

std::string lower(std::string s)
{
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

std::vector<fs::path> allC3d()
{
    std::vector<fs::path> out;
    for (const auto& e : fs::recursive_directory_iterator(kShared))
        if (e.is_regular_file() && lower(e.path().extension().string()) == ".c3d")
            out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

const Json& facts()
{
    static const Json j = [] {
        std::ifstream in(kShared / "facts-ezc3d.json", std::ios::binary);
        std::stringstream ss;
        ss << in.rdbuf();
        return Json::parse(ss.str());
    }();
    return j;
}

std::string key(const fs::path& p)
{
    return fs::relative(p, kShared).generic_string();
}

// Files ezc3d refuses although they are valid, and the file whose numbers they must match.
const std::map<std::string, std::string> kSiblings = {
    { "c3d-org-samples/sample01/Eb015si.c3d", "c3d-org-samples/sample01/Eb015pi.c3d" },
    { "c3d-org-samples/sample01/Eb015sr.c3d", "c3d-org-samples/sample01/Eb015pr.c3d" },
    { "c3d-org-samples/sample02/sgi_int.c3d", "c3d-org-samples/sample02/pc_int.c3d" },
    { "c3d-org-samples/sample02/sgi_real.c3d", "c3d-org-samples/sample02/pc_real.c3d" },
};

// Where our reading deliberately differs from ezc3d's, and why (see docs/c3d.md).
// phasespace_sample: no POINT group at all; ezc3d then sees 0 points, we read the header's 40.
const std::set<std::string> kHeaderOnly = { "c3d-org-samples/sample20/phasespace_sample.c3d" };

void checkAgainstFacts(const Trial& t, const Json& f, const std::string& who, double coordTol)
{
    ASSERT_EQ(t.markers.size(), static_cast<std::size_t>(f["points"].num)) << who;
    EXPECT_EQ(t.frameCount(), static_cast<std::size_t>(f["frames"].num)) << who;
    // ezc3d reports a header first frame of 0 as 1.
    const auto ff = static_cast<std::int64_t>(f["first_frame"].num);
    EXPECT_TRUE(t.firstFrame == ff || (t.firstFrame == 0 && ff == 1)) << who << " first frame " << t.firstFrame << " vs " << ff;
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
    // We read ezc3d's "valid but exactly 0,0,0" samples as missing too.
    const Json& invalid = f["invalid"];
    const Json& zero = f["valid_zero"];
    for (std::size_t m = 0; m < t.markers.size(); ++m) {
        const auto missing = t.frameCount() - t.markers[m].traj.validCount();
        EXPECT_EQ(missing, static_cast<std::size_t>(invalid[m].num + zero[m].num)) << who << " point " << t.markers[m].label;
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
                EXPECT_FALSE(tr.isValid(static_cast<std::int64_t>(fi))) << who << " " << t.markers[m].label << " frame " << fi;
                continue;
            }
            if (zeroed && !tr.isValid(static_cast<std::int64_t>(fi)))
                continue;
            ASSERT_TRUE(tr.isValid(static_cast<std::int64_t>(fi))) << who << " " << t.markers[m].label << " frame " << fi;
            const double xyz[3] = { tr.x[fi], tr.y[fi], tr.z[fi] };
            for (int a = 0; a < 3; ++a)
                EXPECT_NEAR(xyz[a], v[static_cast<std::size_t>(a)].num, coordTol + 1e-6 * std::fabs(xyz[a]))
                    << who << " " << t.markers[m].label << " frame " << fi << " axis " << a;
        }
    }
}

std::size_t trajfillStrings(const C3dMeta::Item& it)
{
    return it.dims.size() >= 2 ? it.dims[1] : (it.dims.empty() ? 0 : 1);
}

const C3dMeta::Item* findItem(const C3dMeta& meta, const std::string& group, const std::string& name)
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

unsigned intelU16(const C3dMeta::Item* it)
{
    if (!it || it->data.size() < 2)
        return 0;
    return static_cast<unsigned>(it->data[0] | (it->data[1] << 8));
}

std::string itemKey(const C3dMeta& meta, const C3dMeta::Item& it)
{
    std::string group;
    for (const auto& g : meta.items)
        if (g.isGroup && g.groupId == it.groupId)
            group = g.name;
    return it.isGroup ? group : group + ":" + it.name;
}

/// Every parameter of the source is in the written file, in the same order, with the same value,
/// except those a write is expected to change; added ones are only standard bookkeeping.
void compareParameterSections(const C3dMeta& before, const C3dMeta& after, const std::string& who)
{
    const std::set<std::string> mayChange = { "POINT:SCALE", "POINT:DATA_START" };
    const std::set<std::string> mayAdd = { "POINT", "ANALOG", "EVENT", "TRIAL", "POINT:USED", "POINT:SCALE", "POINT:RATE",
                                           "POINT:DATA_START", "POINT:FRAMES", "POINT:LABELS", "POINT:UNITS",
                                           "ANALOG:USED", "ANALOG:RATE" };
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
        if (k == "POINT:LABELS" && trajfillStrings(it) < static_cast<std::size_t>(intelU16(findItem(before, "POINT", "USED"))))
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

void roundTrip(const Trial& t, const std::string& who)
{
    const TrialFormat* c3d = builtinFormats().find("c3d");
    std::vector<std::byte> bytes;
    auto st = c3d->write(t, bytes, {});
    ASSERT_TRUE(st.ok()) << who << ": " << st.error().describe();
    auto again = c3d->read(bytes, who + " (written back)", {});
    ASSERT_TRUE(again.ok()) << who << ": " << again.error().describe();
    CompareOptions o;
    o.absTolerance = 1e-4;            // float storage of the coordinates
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
}

} // namespace

TEST(C3dCorpus, EveryFileMatchesTheIndependentReaderAndRoundTrips)
{
    if (!fs::exists(kShared / "facts-ezc3d.json"))
        GTEST_SKIP() << "shared data not found at " << kShared << " (TRAJFILL_SHARED_DATA_DIR); corpus test skipped";
    const Json& files = facts()["files"];
    std::size_t checked = 0, refusedByEzc3d = 0, readByUs = 0;
    for (const auto& path : allC3d()) {
        const std::string k = key(path);
        SCOPED_TRACE(k);
        auto r = readTrialFile(path.string());
        if (!files.has(k)) {
            ADD_FAILURE() << k << " has no entry in facts-ezc3d.json";
            continue;
        }
        const Json& f = files[k];
        if (f.has("error")) {
            ++refusedByEzc3d;
            if (!r) {
                // A clear error naming the file.
                EXPECT_NE(r.error().message.find(path.string()), std::string::npos) << r.error().message;
                continue;
            }
            ++readByUs;
            if (const auto s = kSiblings.find(k); s != kSiblings.end()) {
                const Json& sib = files[s->second];
                // The same trial stored another way: same numbers within the int16 scale.
                checkAgainstFacts(r->trial, sib, k + " (vs " + s->second + ")", 0.2);
            }
            roundTrip(r->trial, k);
            continue;
        }
        ASSERT_TRUE(r.ok()) << k << ": " << r.error().describe();
        if (kHeaderOnly.count(k)) {
            EXPECT_EQ(f["points"].num, 0) << k;
            EXPECT_GT(r->trial.markers.size(), 0u) << k;
        } else {
            // int16 files: ezc3d rounds the scaled value to 4 decimals, as do we here.
            checkAgainstFacts(r->trial, f, k, 1e-3);
        }
        roundTrip(r->trial, k);
        ++checked;
    }
    RecordProperty("checked", static_cast<int>(checked));
    EXPECT_GT(checked, 50u);
    EXPECT_GE(readByUs, 6u) << "the MIPS and float-OFFSET files ezc3d refuses should read";
    (void)refusedByEzc3d;
}
