// SPDX-License-Identifier: GPL-3.0-or-later
#include <trajfill/io/formats.h>

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

using namespace trajfill;
namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}
fs::path tempDir()
{
    auto d = fs::temp_directory_path() / ("trajfill-io-test-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
}
} // namespace

TEST(AtomicWrite, ReplacesContentAndLeavesNoTemporary)
{
    const auto dir = tempDir();
    const auto target = dir / "out.bin";
    {
        std::ofstream(target) << "old";
    }
    const std::string data = "new content";
    ASSERT_TRUE(writeFileAtomic(target.string(), std::as_bytes(std::span(data.data(), data.size()))));
    EXPECT_EQ(slurp(target), data);
    std::size_t files = 0;
    for ([[maybe_unused]] auto& e : fs::directory_iterator(dir))
        ++files;
    EXPECT_EQ(files, 1u);
    fs::remove_all(dir);
}

TEST(AtomicWrite, FailureKeepsExistingFile)
{
    const auto dir = tempDir();
    const auto target = dir / "keep.bin";
    {
        std::ofstream(target) << "precious";
    }
    // A target inside a folder that does not exist cannot be written: nothing else may change.
    const std::string data = "x";
    auto st = writeFileAtomic((dir / "missing" / "keep.bin").string(), std::as_bytes(std::span(data.data(), 1)));
    EXPECT_FALSE(st);
    EXPECT_NE(st.error().message.find("missing"), std::string::npos);
    EXPECT_EQ(slurp(target), "precious");
    fs::remove_all(dir);
}

TEST(ReadTrialFile, NamesTheFileInErrors)
{
    auto r = readTrialFile("/nonexistent/trial.c3d");
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("/nonexistent/trial.c3d"), std::string::npos);
    EXPECT_EQ(r.error().code, ErrorCode::Io);
}

TEST(ReadTrialFile, EmptyFileIsAnError)
{
    const auto dir = tempDir();
    const auto p = dir / "empty.c3d";
    {
        std::ofstream f(p);
    }
    auto r = readTrialFile(p.string());
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ErrorCode::Truncated);
    EXPECT_NE(r.error().message.find("empty"), std::string::npos);
    fs::remove_all(dir);
}

TEST(FormatRegistry, HasEveryBuiltinFormat)
{
    for (const char* id : { "c3d", "trc", "mokka", "nexus-csv", "csv" })
        EXPECT_NE(builtinFormats().find(id), nullptr) << id;
}
