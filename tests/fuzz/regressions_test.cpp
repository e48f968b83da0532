// SPDX-License-Identifier: GPL-3.0-or-later
// Replays every input that once crashed or hung a reader (tests/data/fuzz-regressions/<format>/*):
// each must now give a trial or a clear error.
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
        const TrialFormat* format = builtinFormats().find(dir.path().filename().string());
        ASSERT_NE(format, nullptr) << "unknown format folder " << dir.path();
        for (const auto& f : fs::directory_iterator(dir.path())) {
            std::ifstream in(f.path(), std::ios::binary);
            std::vector<char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
            auto r = format->read(std::as_bytes(std::span(data.data(), data.size())), f.path().string(), {});
            if (!r)
                EXPECT_FALSE(r.error().message.empty()) << f.path();
            ++n;
        }
    }
    RecordProperty("inputs", static_cast<int>(n));
}
