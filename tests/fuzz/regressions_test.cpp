// SPDX-License-Identifier: GPL-3.0-or-later
// Replays every input that once crashed or hung a fuzz target (tests/data/fuzz-regressions/<target>/*): in a
// reader's folder (<format>) each must now give a trial or a clear error; in fill/ and roundtrip/ each must pass
// the checks of fuzz_fill and fuzz_roundtrip (fuzz_checks.h).
#include "fuzz_checks.h"

#include <trajfill/io/formats.h>

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <iterator>

namespace fs = std::filesystem;
using namespace trajfill;

TEST(FuzzRegressions, EveryRecordedInputReadsOrFailsCleanly)
{
    const fs::path root = fs::path(TRAJFILL_TEST_DATA_DIR) / "fuzz-regressions";
    if (!fs::exists(root))
        GTEST_SKIP() << "no fuzz regressions recorded";
    std::size_t n = 0;
    for (const auto& dir : fs::directory_iterator(root)) {
        if (!dir.is_directory())
            continue;
        const std::string target = dir.path().filename().string();
        const TrialFormat* format = builtinFormats().find(target);
        ASSERT_TRUE(format || target == "fill" || target == "roundtrip") << "unknown target folder " << dir.path();
        for (const auto& f : fs::directory_iterator(dir.path())) {
            std::ifstream in(f.path(), std::ios::binary);
            std::vector<char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
            const auto bytes = std::as_bytes(std::span(data.data(), data.size()));
            ++n;
            if (target == "fill") {
                EXPECT_EQ(fuzz::fillInputProblem(bytes), "") << f.path();
                continue;
            }
            if (target == "roundtrip") {
                EXPECT_EQ(fuzz::roundTripInputProblem(bytes), "") << f.path();
                continue;
            }
            auto r = format->read(bytes, f.path().string(), {});
            if (!r)
                EXPECT_FALSE(r.error().message.empty()) << f.path();
        }
    }
    RecordProperty("inputs", static_cast<int>(n));
}
