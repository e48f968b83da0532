// SPDX-License-Identifier: GPL-3.0-or-later
// Every .trc / .csv / .txt under the shared data folder, read through format detection and checked
// against its row in the dataset's PROVENANCE.md (rows, labels, rate, missing samples). Broken and
// documentation files must give an error, never a crash. Skips when the shared data is absent.
#include <trajfill/gaps/gaps.h>
#include <trajfill/io/formats.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace trajfill;

namespace {

/// One PROVENANCE.md table, keyed by the file column; each row maps header -> cell.
using Table = std::map<std::string, std::map<std::string, std::string>>;

std::string trimmed(const std::string& s)
{
    const auto b = s.find_first_not_of(" \t");
    if (b == std::string::npos)
        return {};
    const auto e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
}

std::vector<std::string> cellsOf(const std::string& line)
{
    std::vector<std::string> cells;
    std::string cur;
    // Rows look like "| a | b | c |": split on '|' and drop the outer empties.
    std::istringstream in(line);
    while (std::getline(in, cur, '|'))
        cells.push_back(trimmed(cur));
    if (!cells.empty() && cells.front().empty())
        cells.erase(cells.begin());
    return cells;
}

Table parseProvenance(const fs::path& md)
{
    Table t;
    std::ifstream in(md);
    std::string line;
    std::vector<std::string> header;
    while (std::getline(in, line)) {
        if (line.rfind("|", 0) != 0) {
            header.clear();
            continue;
        }
        auto cells = cellsOf(line);
        if (header.empty()) {
            header = cells;
            continue;
        }
        if (!cells.empty() && cells[0].rfind("---", 0) == 0)
            continue;
        std::map<std::string, std::string> row;
        for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i)
            row[header[i]] = cells[i];
        if (!cells.empty())
            t[cells[0]] = row;
    }
    return t;
}

/// The first whole number in a cell ("44 labels (hdr NumMarkers=44)" -> 44), if the cell starts with one.
std::optional<long long> leadingNumber(const std::string& s)
{
    if (s.empty() || !std::isdigit(static_cast<unsigned char>(s[0])))
        return std::nullopt;
    return std::stoll(s);
}

/// The number right before a phrase ("7306 missing samples" -> 7306).
std::optional<long long> numberBefore(const std::string& s, const std::string& phrase)
{
    const auto p = s.find(phrase);
    if (p == std::string::npos || p < 2)
        return std::nullopt;
    std::size_t e = p;
    while (e > 0 && s[e - 1] == ' ')
        --e;
    std::size_t b = e;
    while (b > 0 && std::isdigit(static_cast<unsigned char>(s[b - 1])))
        --b;
    if (b == e)
        return std::nullopt;
    return std::stoll(s.substr(b, e - b));
}

std::optional<long long> numberAfter(const std::string& s, const std::string& key)
{
    const auto p = s.find(key);
    if (p == std::string::npos)
        return std::nullopt;
    return leadingNumber(s.substr(p + key.size()));
}

std::string lowerExt(const fs::path& p)
{
    std::string e = p.extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return e;
}

} // namespace

TEST(TextCorpus, EveryTextFileMatchesItsProvenanceRow)
{
    const fs::path root(TRAJFILL_SHARED_DATA_DIR);
    if (!fs::is_directory(root))
        GTEST_SKIP() << "shared data not present at " << root;
    std::size_t checked = 0, refused = 0;
    for (const auto& dataset : fs::directory_iterator(root)) {
        if (!dataset.is_directory())
            continue;
        const fs::path md = dataset.path() / "PROVENANCE.md";
        const Table table = fs::exists(md) ? parseProvenance(md) : Table {};
        for (const auto& entry : fs::recursive_directory_iterator(dataset.path())) {
            if (!entry.is_regular_file())
                continue;
            const std::string ext = lowerExt(entry.path());
            if (ext != ".trc" && ext != ".csv" && ext != ".txt")
                continue;
            const std::string rel = fs::relative(entry.path(), dataset.path()).generic_string();
            const std::string where = dataset.path().filename().string() + "/" + rel;
            SCOPED_TRACE(where);
            auto r = readTrialFile(entry.path().string());
            const auto rowIt = table.find(rel);
            if (rowIt == table.end()) {
                // Not described: it must at least read or fail cleanly.
                if (!r.ok()) {
                    EXPECT_FALSE(r.error().message.empty());
                }
                continue;
            }
            const auto& row = rowIt->second;
            const std::string fmt = row.count("format") ? row.at("format") : "";
            if (fmt.find("broken") != std::string::npos || fmt.find("documentation") != std::string::npos) {
                ASSERT_FALSE(r.ok()) << "a broken or non-data file was read as " << r->trial.source.format;
                EXPECT_NE(r.error().message.find(entry.path().filename().string()), std::string::npos)
                    << "the error must name the file: " << r.error().message;
                ++refused;
                continue;
            }
            ASSERT_TRUE(r.ok()) << r.error().describe();
            const Trial& t = r->trial;

            // Rows: "487 rows (hdr 487)".
            const auto rows = leadingNumber(row.at("frames"));
            ASSERT_TRUE(rows.has_value()) << row.at("frames");
            EXPECT_EQ(static_cast<long long>(t.frameCount()), *rows);

            // Labels: "33 labels (hdr NumMarkers=66)" or "13 (unnamed)".
            const std::string& pm = row.at("points / markers");
            const auto labels = leadingNumber(pm);
            ASSERT_TRUE(labels.has_value()) << pm;
            ASSERT_GE(static_cast<long long>(t.markers.size()), *labels);
            const std::size_t named = static_cast<std::size_t>(*labels);
            if (pm.find("labels") != std::string::npos) {
                for (std::size_t m = 0; m < named; ++m) {
                    EXPECT_EQ(t.markers[m].label.rfind("Unlabel#", 0), std::string::npos) << "marker " << m;
                }
            }
            if (const auto hdr = numberAfter(pm, "NumMarkers="); hdr && *hdr != *labels) {
                const bool warned = std::any_of(r->warnings.begin(), r->warnings.end(),
                    [](const std::string& w) { return w.find("NumMarkers") != std::string::npos; });
                EXPECT_TRUE(warned) << "header NumMarkers disagrees with the labels and must be reported";
            }

            // Rate: "100.00"; "(50 Hz, from source C3D)" means the file does not carry it.
            const std::string& rate = row.at("rate Hz");
            if (!rate.empty() && rate[0] != '(') {
                EXPECT_NEAR(t.frameRate, std::stod(rate), 1e-9);
            }

            // Missing samples over the described markers.
            std::size_t missing = 0, withGaps = 0, allEmpty = 0;
            for (std::size_t m = 0; m < named; ++m) {
                const auto s = summarizeGaps(t.markers[m].traj, m);
                missing += s.missing;
                if (s.neverSeen)
                    ++allEmpty;
                else if (s.missing > 0)
                    ++withGaps;
            }
            const std::string& gaps = row.at("gaps (physical markers)");
            if (gaps == "none") {
                EXPECT_EQ(missing, 0u);
            } else if (const auto n = numberBefore(gaps, "missing samples")) {
                EXPECT_EQ(static_cast<long long>(missing), *n);
                if (const auto g = numberBefore(gaps, "markers with gaps")) {
                    EXPECT_EQ(static_cast<long long>(withGaps), *g);
                }
                if (const auto a = numberBefore(gaps, "all-empty")) {
                    EXPECT_EQ(static_cast<long long>(allEmpty), *a);
                }
            } else if (const auto cells = numberBefore(gaps, "NaN cells")) {
                // Each missing sample has one to three NaN cells.
                EXPECT_LE(static_cast<long long>(missing), *cells);
                EXPECT_GE(static_cast<long long>(missing) * 3, *cells);
            } else if (const auto empty = numberBefore(gaps, "empty cells")) {
                if (*empty == 0) {
                    EXPECT_EQ(missing, 0u);
                }
            } else {
                ADD_FAILURE() << "gaps column not understood: " << gaps;
            }

            // Written back in its own format (Nexus CSV, which is read-only, as TRC) and read again:
            // everything the format carries is kept.
            const std::string id = t.source.format == "nexus-csv" ? "trc" : t.source.format;
            const TrialFormat* f = builtinFormats().find(id);
            ASSERT_NE(f, nullptr);
            std::vector<std::byte> out;
            WriteOptions wo;
            wo.precision = 12; // Mokka text: 12 significant digits; TRC and CSV write exact values
            const double tol = id == "mokka" ? 1e-11 : 0.0;
            ASSERT_TRUE(f->write(t, out, wo).ok());
            auto back = f->read(out, where + " (written back)", {});
            ASSERT_TRUE(back.ok()) << back.error().describe();
            const Trial& u = back->trial;
            ASSERT_EQ(u.markers.size(), t.markers.size());
            ASSERT_EQ(u.frameCount(), t.frameCount());
            EXPECT_EQ(u.firstFrame, t.firstFrame);
            EXPECT_DOUBLE_EQ(u.frameRate, t.frameRate);
            EXPECT_EQ(u.units, t.units);
            std::size_t differ = 0;
            for (std::size_t m = 0; m < t.markers.size(); ++m) {
                EXPECT_EQ(u.markers[m].label, t.markers[m].label);
                const Trajectory& p = t.markers[m].traj;
                const Trajectory& q = u.markers[m].traj;
                auto same = [tol](double a, double b) { return std::fabs(a - b) <= tol * std::fabs(a); };
                for (std::size_t i = 0; i < p.frameCount(); ++i)
                    if (p.valid[i] != q.valid[i]
                        || (p.valid[i] && !(same(p.x[i], q.x[i]) && same(p.y[i], q.y[i]) && same(p.z[i], q.z[i]))))
                        ++differ;
            }
            EXPECT_EQ(differ, 0u) << "samples changed by a write and read back";
            ++checked;
        }
    }
    EXPECT_GE(checked, 10u) << "the shared data should hold at least ten described text files";
    EXPECT_GE(refused, 2u) << "Empty.trc and Truncated.trc at least";
    RecordProperty("checked", static_cast<int>(checked));
    RecordProperty("refused", static_cast<int>(refused));
}
