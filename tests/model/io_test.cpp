// SPDX-License-Identifier: GPL-3.0-or-later
#include <trajfill/io/formats.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <vector>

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

namespace {
/// The names of the files in a folder.
std::vector<std::string> filesIn(const fs::path& dir)
{
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir))
        names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}
} // namespace

TEST(AtomicWrite, FailureToCreateTheTemporaryKeepsExistingFile)
{
    const auto dir = tempDir();
    // A name of 240 bytes is a valid file name, but the temporary file beside it
    // (".<name>.trajfill-N.tmp") is longer than any file system allows (NAME_MAX 255).
    const auto target = dir / (std::string(240, 'k') + ".bin");
    {
        std::ofstream(target) << "precious";
    }
    ASSERT_EQ(slurp(target), "precious");
    const std::string data = "new content that must not arrive";
    auto st = writeFileAtomic(target.string(), std::as_bytes(std::span(data.data(), data.size())));
    ASSERT_FALSE(st);
    EXPECT_EQ(st.error().code, ErrorCode::Io);
    EXPECT_NE(st.error().message.find("cannot create a temporary file"), std::string::npos) << st.error().message;
    EXPECT_EQ(slurp(target), "precious");
    EXPECT_EQ(filesIn(dir), std::vector<std::string> { target.filename().string() });
    fs::remove_all(dir);
}

TEST(AtomicWrite, FailureWhileWritingKeepsExistingFileAndRemovesTheTemporary)
{
    const auto dir = tempDir();
    const auto target = dir / "keep.bin";
    {
        std::ofstream(target) << "precious";
    }
    ASSERT_EQ(slurp(target), "precious");
    // Files of this process may not grow past 4 KiB (works for root too): writing 1 MiB fails
    // part-way with EFBIG, after the temporary file was created and partly written.
    struct rlimit saved
    {
    };
    ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
    const auto oldHandler = std::signal(SIGXFSZ, SIG_IGN);
    struct rlimit small = saved;
    small.rlim_cur = 4096;
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
    const std::string data(1 << 20, 'x');
    auto st = writeFileAtomic(target.string(), std::as_bytes(std::span(data.data(), data.size())));
    ::setrlimit(RLIMIT_FSIZE, &saved);
    std::signal(SIGXFSZ, oldHandler);
    ASSERT_FALSE(st);
    EXPECT_EQ(st.error().code, ErrorCode::Io);
    EXPECT_NE(st.error().message.find("writing failed"), std::string::npos) << st.error().message;
    EXPECT_NE(st.error().message.find("the existing file was not touched"), std::string::npos);
    EXPECT_EQ(slurp(target), "precious");
    EXPECT_EQ(filesIn(dir), std::vector<std::string> { "keep.bin" });
    fs::remove_all(dir);
}

TEST(AtomicWrite, TargetInAMissingFolderFails)
{
    const auto dir = tempDir();
    const std::string data = "x";
    auto st = writeFileAtomic((dir / "missing" / "keep.bin").string(), std::as_bytes(std::span(data.data(), 1)));
    ASSERT_FALSE(st);
    EXPECT_NE(st.error().message.find("missing"), std::string::npos);
    EXPECT_FALSE(fs::exists(dir / "missing"));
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
