// SPDX-License-Identifier: GPL-3.0-or-later
// `cmake --install` of this build into a temporary prefix: the programs, the desktop entry (checked by
// desktop-file-validate), the icons, the MIME types (compiled by update-mime-database), the man pages (the
// CLI's names every subcommand `trajfill-cli --help` lists), the licence and the sample trials; then the
// installed trajfill-cli runs on the installed sample.
#include "sample_paths.h"

#include <trajfill/io/formats.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

namespace {

const std::string kAppId = "io.github.trajfill.TrajFill";

std::string slurp(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// 'text' for the shell, single-quoted.
std::string quote(const std::string& text)
{
    std::string q = "'";
    for (char c : text)
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

struct Proc
{
    int status = -1;
    std::string out, err;
};

/// Runs a shell command line with stdout and stderr captured in files of `dir`.
Proc run(const std::string& command, const fs::path& dir)
{
    const fs::path out = dir / "run.out", err = dir / "run.err";
    const int raw = std::system((command + " >" + quote(out.string()) + " 2>" + quote(err.string())).c_str());
    Proc r;
    r.status = raw == -1 ? -1 : WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
}

bool haveTool(const std::string& name)
{
    return std::system(("command -v " + name + " >/dev/null 2>&1").c_str()) == 0;
}

/// Width and height from a PNG's IHDR chunk; {0, 0} when the file is not a PNG.
std::array<std::uint32_t, 2> pngSize(const fs::path& p)
{
    const std::string s = slurp(p);
    if (s.size() < 24 || s.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0 || s.compare(12, 4, "IHDR") != 0)
        return { 0, 0 };
    auto be32 = [&](std::size_t at) {
        std::uint32_t v = 0;
        for (std::size_t i = 0; i < 4; ++i)
            v = (v << 8) | static_cast<unsigned char>(s[at + i]);
        return v;
    };
    return { be32(16), be32(20) };
}

/// The key's value in a desktop entry's [Desktop Entry] group.
std::string desktopValue(const std::string& entry, const std::string& key)
{
    std::istringstream in(entry);
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(key + "=", 0) == 0)
            return line.substr(key.size() + 1);
    return {};
}

/// The subcommand names in the "Subcommands:" section of CLI11's help text.
std::vector<std::string> subcommandsOf(const std::string& help)
{
    std::vector<std::string> names;
    std::istringstream in(help);
    std::string line;
    bool inSection = false;
    while (std::getline(in, line)) {
        if (line == "Subcommands:" || line == "SUBCOMMANDS:") {
            inSection = true;
            continue;
        }
        if (!inSection)
            continue;
        if (line.empty() || line[0] != ' ')
            break;
        const auto first = line.find_first_not_of(' ');
        if (first == std::string::npos || first > 4)
            continue; // a wrapped description
        names.push_back(line.substr(first, line.find(' ', first) - first));
    }
    return names;
}

class Installed : public ::testing::Test
{
protected:
    static void SetUpTestSuite()
    {
        s_root = fs::temp_directory_path() / ("trajfill-install-test-" + std::to_string(::getpid()));
        fs::remove_all(s_root);
        fs::create_directories(s_root);
        s_prefix = s_root / "prefix";
        s_install = run(quote(TRAJFILL_CMAKE_COMMAND) + " --install " + quote(TRAJFILL_BUILD_DIR) + " --prefix "
                + quote(s_prefix.string()),
            s_root);
    }
    static void TearDownTestSuite()
    {
        std::error_code ec;
        fs::remove_all(s_root, ec);
    }
    void SetUp() override
    {
        ASSERT_EQ(s_install.status, 0) << "cmake --install failed:\n" << s_install.out << s_install.err;
    }

    static fs::path s_root, s_prefix;
    static Proc s_install;
};

fs::path Installed::s_root, Installed::s_prefix;
Proc Installed::s_install;

TEST_F(Installed, ProgramsAreExecutable)
{
    std::vector<std::string> programs { "trajfill-cli" };
    if (TRAJFILL_INSTALL_HAS_UI)
        programs.push_back("trajfill");
    for (const std::string& name : programs) {
        const fs::path p = s_prefix / "bin" / name;
        ASSERT_TRUE(fs::is_regular_file(p)) << p;
        EXPECT_NE(fs::status(p).permissions() & fs::perms::owner_exec, fs::perms::none) << p;
    }
}

TEST_F(Installed, DesktopEntryValidatesAndOpensC3dAndTrc)
{
    if (!TRAJFILL_INSTALL_HAS_UI)
        GTEST_SKIP() << "built without the editor: no desktop entry";
    const fs::path entry = s_prefix / "share/applications" / (kAppId + ".desktop");
    ASSERT_TRUE(fs::is_regular_file(entry)) << entry;
    ASSERT_TRUE(haveTool("desktop-file-validate")) << "desktop-file-validate missing (scripts/deps.sh installs it)";
    const Proc v = run("desktop-file-validate " + quote(entry.string()), s_root);
    EXPECT_EQ(v.status, 0) << v.out << v.err;
    EXPECT_EQ(v.out + v.err, "") << "desktop-file-validate has remarks";

    const std::string text = slurp(entry);
    // One file per editor window: the editor opens the one file it is given (%f, not %F).
    EXPECT_EQ(desktopValue(text, "Exec"), "trajfill %f");
    EXPECT_EQ(desktopValue(text, "Type"), "Application");
    const std::string mime = desktopValue(text, "MimeType");
    EXPECT_NE(mime.find("application/x-c3d;"), std::string::npos) << mime;
    EXPECT_NE(mime.find("text/x-trc;"), std::string::npos) << mime;
    // The icon the entry names is installed under that name.
    const std::string icon = desktopValue(text, "Icon");
    EXPECT_EQ(icon, kAppId);
    EXPECT_TRUE(fs::is_regular_file(s_prefix / "share/icons/hicolor/scalable/apps" / (icon + ".svg")));
}

TEST_F(Installed, IconsAreSvgAndPngsOfTheirSize)
{
    if (!TRAJFILL_INSTALL_HAS_UI)
        GTEST_SKIP() << "built without the editor: no icons";
    const fs::path svg = s_prefix / "share/icons/hicolor/scalable/apps" / (kAppId + ".svg");
    ASSERT_TRUE(fs::is_regular_file(svg));
    EXPECT_NE(slurp(svg).find("<svg"), std::string::npos);
    for (std::uint32_t n : { 16u, 22u, 24u, 32u, 48u, 64u, 128u, 256u }) {
        const std::string dir = std::to_string(n) + "x" + std::to_string(n);
        const fs::path png = s_prefix / "share/icons/hicolor" / dir / "apps" / (kAppId + ".png");
        ASSERT_TRUE(fs::is_regular_file(png)) << png;
        const auto size = pngSize(png);
        EXPECT_EQ(size[0], n) << png;
        EXPECT_EQ(size[1], n) << png;
    }
}

TEST_F(Installed, MimePackageCompilesWithItsGlobs)
{
    const fs::path xml = s_prefix / "share/mime/packages/trajfill.xml";
    ASSERT_TRUE(fs::is_regular_file(xml)) << xml;
    ASSERT_TRUE(haveTool("update-mime-database")) << "update-mime-database missing (package shared-mime-info)";
    // update-mime-database writes its caches beside packages/: into a copy, not the prefix.
    const fs::path mime = s_root / "mime-check" / "mime";
    fs::create_directories(mime / "packages");
    fs::copy_file(xml, mime / "packages/trajfill.xml", fs::copy_options::overwrite_existing);
    const Proc u = run("update-mime-database -V " + quote(mime.string()), s_root);
    ASSERT_EQ(u.status, 0) << u.out << u.err;
    // It reports XML it does not understand as a warning, and still exits 0.
    EXPECT_EQ(u.err.find("Unknown"), std::string::npos) << u.err;
    EXPECT_EQ(u.err.find("rror"), std::string::npos) << u.err;
    const std::string globs = slurp(mime / "globs2");
    EXPECT_NE(globs.find(":application/x-c3d:*.c3d"), std::string::npos) << globs;
    EXPECT_NE(globs.find(":text/x-trc:*.trc"), std::string::npos) << globs;
    const std::string magic = slurp(mime / "magic");
    EXPECT_NE(magic.find("[60:application/x-c3d]"), std::string::npos);
    EXPECT_NE(magic.find("PathFileType"), std::string::npos);
    EXPECT_NE(slurp(mime / "subclasses").find("text/x-trc text/plain"), std::string::npos);
}

TEST_F(Installed, LicenceCopyrightAndSamples)
{
    const fs::path share = s_prefix / "share/trajfill";
    ASSERT_TRUE(fs::is_regular_file(share / "LICENSE"));
    EXPECT_NE(slurp(share / "LICENSE").find("GNU GENERAL PUBLIC LICENSE"), std::string::npos);
    const std::string copyright = slurp(s_prefix / "share/doc/trajfill/copyright");
    EXPECT_EQ(copyright.rfind("Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/", 0), 0u);
    EXPECT_NE(copyright.find("License: GPL-3.0-or-later"), std::string::npos);
    // Every bundled sample is installed byte for byte, with its provenance, and is read as a trial.
    std::size_t trials = 0;
    for (const auto& e : fs::directory_iterator(TRAJFILL_SAMPLES_DIR)) {
        const fs::path installed = share / "samples" / e.path().filename();
        ASSERT_TRUE(fs::is_regular_file(installed)) << installed;
        EXPECT_EQ(slurp(installed), slurp(e.path())) << installed;
        if (e.path().extension() == ".md")
            continue;
        const auto r = trajfill::readTrialFile(installed.string());
        ASSERT_TRUE(r.ok()) << installed;
        EXPECT_GT(r->trial.markers.size(), 0u);
        // A sample's licence is in the copyright file under its installed path.
        EXPECT_NE(copyright.find("share/trajfill/samples/" + e.path().filename().string()), std::string::npos)
            << e.path().filename();
        ++trials;
    }
    EXPECT_GE(trials, 3u);
}

TEST_F(Installed, CliManPageNamesEverySubcommand)
{
    const fs::path page = s_prefix / "share/man/man1/trajfill-cli.1";
    ASSERT_TRUE(fs::is_regular_file(page)) << page;
    const std::string man = slurp(page);
    const Proc help = run(quote((s_prefix / "bin/trajfill-cli").string()) + " --help", s_root);
    ASSERT_EQ(help.status, 0) << help.err;
    const std::vector<std::string> commands = subcommandsOf(help.out);
    // The help lists at least the commands of the first release (a parse that finds nothing fails here).
    for (const char* known : { "info", "gaps", "convert", "methods", "fill", "evaluate", "paper", "check", "edit" })
        EXPECT_NE(std::find(commands.begin(), commands.end(), known), commands.end()) << known << "\n" << help.out;
    for (const std::string& name : commands) {
        // A heading of its own: .SS "trajfill-cli NAME ..." (NAME followed by a space or the quote).
        const std::regex heading("^\\.SS \"trajfill-cli " + name + "[ \"]", std::regex::multiline);
        EXPECT_TRUE(std::regex_search(man, heading))
            << "trajfill-cli " << name << " is not documented in resources/man/trajfill-cli.1.in";
    }
    // The version the page names is this build's.
    EXPECT_NE(man.find("\"TrajFill " TRAJFILL_PROJECT_VERSION "\""), std::string::npos);
    if (TRAJFILL_INSTALL_HAS_UI) {
        const std::string editor = slurp(s_prefix / "share/man/man1/trajfill.1");
        EXPECT_EQ(editor.rfind(".\\\"", 0), 0u);
        EXPECT_NE(editor.find(".TH TRAJFILL 1"), std::string::npos);
        // Every option the editor's --help shows is described.
        const Proc eh =
            run("QT_QPA_PLATFORM=offscreen " + quote((s_prefix / "bin/trajfill").string()) + " --help", s_root);
        ASSERT_EQ(eh.status, 0) << eh.err;
        const std::regex option("--[a-z]+");
        std::set<std::string> options;
        for (auto it = std::sregex_iterator(eh.out.begin(), eh.out.end(), option); it != std::sregex_iterator(); ++it)
            options.insert(it->str());
        EXPECT_GE(options.size(), 5u) << eh.out;
        for (const std::string& o : options) {
            std::string troff;
            for (char c : o)
                troff += c == '-' ? std::string("\\-") : std::string(1, c);
            const bool described =
                editor.find(".BI " + troff) != std::string::npos || editor.find(".B " + troff) != std::string::npos;
            EXPECT_TRUE(described) << o << " is not described in resources/man/trajfill.1.in";
        }
    }
}

TEST_F(Installed, InstalledCliReadsTheInstalledSample)
{
    const std::string cli = quote((s_prefix / "bin/trajfill-cli").string());
    const Proc version = run(cli + " --version", s_root);
    ASSERT_EQ(version.status, 0) << version.err;
    EXPECT_EQ(version.out.rfind(TRAJFILL_PROJECT_VERSION, 0), 0u) << version.out;

    const fs::path sample = s_prefix / "share/trajfill/samples/walkingOptiTrack.c3d";
    const Proc info = run(cli + " info --json " + quote(sample.string()), s_root);
    ASSERT_EQ(info.status, 0) << info.err;
    // What the sample's provenance says it is: 3361 frames at 160 Hz from frame 0, 12 markers.
    EXPECT_TRUE(std::regex_search(info.out, std::regex("\"frames\":\\s*3361[,}]"))) << info.out;
    EXPECT_TRUE(std::regex_search(info.out, std::regex("\"first_frame\":\\s*0[,}]"))) << info.out;
    EXPECT_TRUE(std::regex_search(info.out, std::regex("\"frame_rate\":\\s*160[,}]"))) << info.out;
}

// trajfill-cli's sample lookup: <exe dir>/../share/trajfill/samples first, then the compiled-in source path.
TEST(SamplePaths, InstalledTreeBeforeTheCompiledInPath)
{
    const fs::path root = fs::temp_directory_path() / ("trajfill-sample-paths-" + std::to_string(::getpid()));
    fs::remove_all(root);
    fs::create_directories(root / "usr/bin");
    fs::create_directories(root / "usr/share/trajfill/samples");
    fs::create_directories(root / "src/resources/samples");
    std::ofstream(root / "usr/share/trajfill/samples/a.c3d") << "installed";
    std::ofstream(root / "src/resources/samples/a.c3d") << "source";
    std::ofstream(root / "src/resources/samples/b.c3d") << "source";
    const std::string compiled = (root / "src/resources/samples").string();
    using trajfill::cli::findSampleFileIn;
    EXPECT_EQ(
        findSampleFileIn(root / "usr/bin", compiled, "a.c3d"), (root / "usr/share/trajfill/samples/a.c3d").string());
    // Not installed: the source tree's copy; neither: the compiled-in path, so the error names it.
    EXPECT_EQ(findSampleFileIn(root / "usr/bin", compiled, "b.c3d"), compiled + "/b.c3d");
    EXPECT_EQ(findSampleFileIn(root / "usr/bin", compiled, "c.c3d"), compiled + "/c.c3d");
    EXPECT_EQ(findSampleFileIn({}, compiled, "a.c3d"), compiled + "/a.c3d");
    // A directory of that name is not a sample.
    fs::create_directories(root / "usr/share/trajfill/samples/d.c3d");
    EXPECT_EQ(findSampleFileIn(root / "usr/bin", compiled, "d.c3d"), compiled + "/d.c3d");
    // The running test's own directory is where /proc/self/exe says.
    EXPECT_EQ(
        fs::canonical(trajfill::cli::executableDir()), fs::canonical(fs::read_symlink("/proc/self/exe").parent_path()));
    fs::remove_all(root);
}

} // namespace
