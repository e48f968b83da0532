// SPDX-License-Identifier: GPL-3.0-or-later
// Every C3D under the shared data folder against what an independent reader (ezc3d 1.5.9) saw
// in it (facts-ezc3d.json), then written back by us and read again. Skips when the folder is absent.
#include "../c3d/c3d_test_helpers.h"

#include <trajfill/io/formats.h>
#include <trajfill/model/compare.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <set>
#include <sstream>

namespace fs = std::filesystem;
using namespace trajfill;
using namespace trajfill::test;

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
                Trial back;
                roundTrip(r->trial, k, &back);
                checkAgainstFacts(back, sib, k + " written back (vs " + s->second + ")", 0.2);
                continue;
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
        Trial back;
        roundTrip(r->trial, k, &back);
        // What we wrote, read again, is still what the independent reader saw in the original.
        if (!kHeaderOnly.count(k))
            checkAgainstFacts(back, f, k + " written back", 1e-3);
        ++checked;
    }
    RecordProperty("checked", static_cast<int>(checked));
    EXPECT_GT(checked, 50u);
    EXPECT_GE(readByUs, 6u) << "the MIPS and float-OFFSET files ezc3d refuses should read";
    (void)refusedByEzc3d;
}
