// SPDX-License-Identifier: GPL-3.0-or-later
// resources/mime/trajfill.xml compiled by update-mime-database and read through Qt's MIME database (what a
// Qt or GLib file manager does): real C3D and TRC files, copied without their extension, are told by content
// alone the same way TrajFill's own readers sniff them; the globs take *.c3d / *.C3D and *.trc.
#include <trajfill/io/formats.h>

#include <QCoreApplication>
#include <QMimeDatabase>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

namespace {

fs::path g_root; // the temporary XDG data dir holding mime/

std::string slurp(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// The reader TrajFill picks for these bytes without a file name ("" when none).
std::string sniffedFormat(const fs::path& p)
{
    std::string head = slurp(p).substr(0, 4096);
    const auto* bytes = reinterpret_cast<const std::byte*>(head.data());
    const trajfill::TrialFormat* f = trajfill::builtinFormats().detect({ bytes, head.size() }, "");
    return f ? f->id() : std::string();
}

/// The MIME type of the file's content alone: a copy without extension.
std::string mimeByContent(const fs::path& p)
{
    static int n = 0;
    const fs::path copy = g_root / "files" / ("file" + std::to_string(++n));
    fs::create_directories(copy.parent_path());
    fs::copy_file(p, copy, fs::copy_options::overwrite_existing);
    return QMimeDatabase()
        .mimeTypeForFile(QString::fromStdString(copy.string()), QMimeDatabase::MatchContent)
        .name()
        .toStdString();
}

std::vector<fs::path> filesIn(const fs::path& dir)
{
    std::vector<fs::path> files;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.is_regular_file() && e.path().extension() != ".md" && e.path().extension() != ".json")
            files.push_back(e.path());
    return files;
}

TEST(MimeMagic, CommittedC3dFilesAreToldByContent)
{
    std::vector<fs::path> files = filesIn(std::string(TRAJFILL_TEST_DATA_DIR) + "/c3d");
    for (const fs::path& p : filesIn(TRAJFILL_SAMPLES_DIR))
        files.push_back(p);
    int c3d = 0, other = 0;
    for (const fs::path& p : files) {
        const std::string mime = mimeByContent(p);
        if (sniffedFormat(p) == "c3d") {
            EXPECT_EQ(mime, "application/x-c3d") << p;
            ++c3d;
        } else {
            EXPECT_NE(mime, "application/x-c3d") << p; // e.g. text-named.c3d, empty.c3d
            ++other;
        }
    }
    EXPECT_GE(c3d, 15);
    EXPECT_GE(other, 2);
}

TEST(MimeMagic, ParameterSectionsAfterBlockTwo)
{
    // c3d.org's sample08 has files whose parameters start in block 7 and 11 (byte 0 of the header).
    const fs::path dir = std::string(TRAJFILL_SHARED_DATA_DIR) + "/c3d-org-samples/sample08";
    if (!fs::is_directory(dir))
        GTEST_SKIP() << dir << " not present";
    for (const char* name : { "TESTBPI.c3d", "TESTDPI.c3d" }) {
        const fs::path p = dir / name;
        ASSERT_TRUE(fs::is_regular_file(p)) << p;
        ASSERT_NE(slurp(p).substr(0, 1), std::string(1, '\x02'));
        EXPECT_EQ(sniffedFormat(p), "c3d") << p;
        EXPECT_EQ(mimeByContent(p), "application/x-c3d") << p;
    }
}

TEST(MimeMagic, TrcFilesAreToldByContent)
{
    int trc = 0, other = 0;
    for (const fs::path& p : filesIn(std::string(TRAJFILL_TEST_DATA_DIR) + "/text")) {
        const std::string mime = mimeByContent(p);
        if (sniffedFormat(p) == "trc" && slurp(p).rfind("PathFileType", 0) == 0) {
            EXPECT_EQ(mime, "text/x-trc") << p;
            EXPECT_TRUE(
                QMimeDatabase().mimeTypeForName(QStringLiteral("text/x-trc")).inherits(QStringLiteral("text/plain")));
            ++trc;
        } else {
            EXPECT_NE(mime, "text/x-trc") << p;
            EXPECT_NE(mime, "application/x-c3d") << p;
            ++other;
        }
    }
    EXPECT_GE(trc, 4);
    EXPECT_GE(other, 5);
}

TEST(MimeMagic, GlobsTakeTheExtensionsInAnyCase)
{
    QMimeDatabase db;
    for (const char* name : { "walk.c3d", "561xxa01_anonym.C3D" })
        EXPECT_EQ(db.mimeTypeForFile(QString::fromLatin1(name), QMimeDatabase::MatchExtension).name().toStdString(),
            "application/x-c3d")
            << name;
    EXPECT_EQ(db.mimeTypeForFile(QStringLiteral("Gait.trc"), QMimeDatabase::MatchExtension).name().toStdString(),
        "text/x-trc");
    EXPECT_EQ(
        db.mimeTypeForName(QStringLiteral("application/x-c3d")).comment().toStdString(), "C3D motion-capture data");
}

} // namespace

int main(int argc, char** argv)
{
    ::testing::InitGoogleTest(&argc, argv);
    // A data dir of our own ahead of the system's, holding only trajfill.xml compiled by update-mime-database;
    // set before Qt's MIME database is first used.
    g_root = fs::temp_directory_path() / ("trajfill-mime-test-" + std::to_string(::getpid()));
    fs::remove_all(g_root);
    fs::create_directories(g_root / "mime/packages");
    fs::copy_file(TRAJFILL_MIME_XML, g_root / "mime/packages/trajfill.xml");
    const std::string cmd = "update-mime-database '" + (g_root / "mime").string() + "'";
    if (std::system(cmd.c_str()) != 0) {
        std::fprintf(stderr, "%s failed (needs shared-mime-info)\n", cmd.c_str());
        return 1;
    }
    const char* old = std::getenv("XDG_DATA_DIRS");
    const std::string dirs = g_root.string() + ":" + (old && *old ? old : "/usr/local/share:/usr/share");
    ::setenv("XDG_DATA_DIRS", dirs.c_str(), 1);
    QCoreApplication app(argc, argv);
    const int rc = RUN_ALL_TESTS();
    std::error_code ec;
    fs::remove_all(g_root, ec);
    return rc;
}
