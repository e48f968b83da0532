// SPDX-License-Identifier: GPL-3.0-or-later
// WriteOptions::precision in every text writer, on a real float C3D trial (Eb015pr.c3d, Intel
// float): N significant digits when asked, exact by default; the TRC header names the file written.
#include "text_test_util.h"

#include <cmath>
#include <gtest/gtest.h>
#include <string>
#include <vector>

using namespace trajfill;
using namespace trajfill::test;

namespace {

const Trial& floatTrial()
{
    static const Trial t = [] {
        auto r = readTrialFile(std::string(TRAJFILL_TEST_DATA_DIR) + "/c3d/Eb015pr.c3d");
        EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().describe());
        return r.ok() ? r->trial : Trial {};
    }();
    return t;
}

std::string slurpFile(const std::string& path)
{
    const auto bytes = fileBytes(path);
    return { reinterpret_cast<const char*>(bytes.data()), bytes.size() };
}

std::vector<std::string> lines(const std::string& text)
{
    std::vector<std::string> out;
    std::size_t start = 0;
    while (start < text.size()) {
        const auto nl = text.find('\n', start);
        out.push_back(text.substr(start, nl == std::string::npos ? std::string::npos : nl - start));
        if (nl == std::string::npos)
            break;
        start = nl + 1;
    }
    return out;
}

std::vector<std::string> cells(const std::string& line, char sep)
{
    std::vector<std::string> out;
    std::size_t start = 0;
    for (;;) {
        const auto p = line.find(sep, start);
        out.push_back(line.substr(start, p == std::string::npos ? std::string::npos : p - start));
        if (p == std::string::npos)
            return out;
        start = p + 1;
    }
}

/// Significant digits of a number as written: the digits of its mantissa without leading and
/// trailing zeros ("215.546" -> 6, "-0.00120" -> 2, "1.5e-05" -> 2).
int significantDigits(const std::string& cell)
{
    std::string digits;
    for (char c : cell) {
        if (c == 'e' || c == 'E')
            break;
        if (c >= '0' && c <= '9')
            digits += c;
    }
    const auto first = digits.find_first_not_of('0');
    if (first == std::string::npos)
        return 0;
    const auto last = digits.find_last_not_of('0');
    return static_cast<int>(last - first + 1);
}

struct CoordinateCells
{
    std::vector<std::string> text;
    int mostDigits = 0;
    bool anyExponent = false;
};

/// The coordinate cells of a written file: TRC rows start after the 5 header lines and the empty
/// line, CSV rows after the header line; both have Frame and Time first.
CoordinateCells coordinateCells(const std::string& id, const std::string& text)
{
    const auto all = lines(text);
    const std::size_t firstRow = id == "trc" ? 6 : 1;
    const char sep = id == "trc" ? '\t' : ',';
    CoordinateCells out;
    for (std::size_t i = firstRow; i < all.size(); ++i) {
        const auto row = cells(all[i], sep);
        for (std::size_t c = 2; c < row.size(); ++c) {
            if (row[c].empty())
                continue;
            out.text.push_back(row[c]);
            out.mostDigits = std::max(out.mostDigits, significantDigits(row[c]));
            out.anyExponent = out.anyExponent || row[c].find_first_of("eE") != std::string::npos;
        }
    }
    return out;
}

/// The largest relative difference between the valid samples of two trials of the same layout.
double largestRelativeDifference(const Trial& a, const Trial& b)
{
    double worst = 0.0;
    for (std::size_t m = 0; m < a.markers.size(); ++m) {
        const Trajectory& ta = a.markers[m].traj;
        const Trajectory& tb = b.markers[m].traj;
        for (std::size_t i = 0; i < ta.frameCount(); ++i) {
            if (!ta.valid[i])
                continue;
            EXPECT_TRUE(tb.valid[i]) << a.markers[m].label << " frame " << i;
            for (const auto& [va, vb] :
                { std::pair { ta.x[i], tb.x[i] }, std::pair { ta.y[i], tb.y[i] }, std::pair { ta.z[i], tb.z[i] } }) {
                if (va != vb)
                    worst = std::max(worst, std::fabs(va - vb) / std::max(std::fabs(va), 1e-300));
            }
        }
    }
    return worst;
}

std::string tempPath(const std::string& name)
{
    return ::testing::TempDir() + "/trajfill-precision-" + name;
}

} // namespace

TEST(ExportPrecision, TrcAndCsvWriteTheSignificantDigitsAsked)
{
    const Trial& t = floatTrial();
    ASSERT_FALSE(t.markers.empty());
    for (const char* id : { "trc", "csv", "mokka" }) {
        for (const int digits : { 3, 6 }) {
            const std::string path = tempPath(std::string("walk.") + (std::string(id) == "mokka" ? "txt" : id));
            WriteOptions o;
            o.precision = digits;
            ASSERT_TRUE(writeTrialFile(t, path, id, o).ok()) << id;
            const std::string text = slurpFile(path);
            if (std::string(id) != "mokka") {
                const CoordinateCells c = coordinateCells(id, text);
                ASSERT_GT(c.text.size(), 1000u) << id;
                EXPECT_LE(c.mostDigits, digits) << id << " at " << digits << " digits";
                // Floats from the C3D need more than 6 digits: the precision was applied, not just met.
                EXPECT_EQ(c.mostDigits, digits) << id << " at " << digits << " digits";
                if (std::string(id) == "trc") {
                    EXPECT_FALSE(c.anyExponent) << "TRC keeps fixed notation";
                }
            }
            auto back = readTrialFile(path);
            ASSERT_TRUE(back.ok()) << back.error().describe();
            expectSameLayout(t, back->trial, id);
            const double rel = largestRelativeDifference(t, back->trial);
            EXPECT_LE(rel, 0.5 * std::pow(10.0, 1 - digits) * (1 + 1e-9)) << id << " at " << digits << " digits";
            EXPECT_GT(rel, 0.0) << id << " at " << digits << " digits";
            std::remove(path.c_str());
        }
    }
}

TEST(ExportPrecision, DefaultIsExact)
{
    const Trial& t = floatTrial();
    for (const char* id : { "trc", "csv", "mokka" }) {
        const std::string path = tempPath(std::string("exact.") + (std::string(id) == "mokka" ? "txt" : id));
        ASSERT_TRUE(writeTrialFile(t, path, id).ok()) << id;
        auto back = readTrialFile(path);
        ASSERT_TRUE(back.ok()) << back.error().describe();
        expectSameLayout(t, back->trial, id);
        // TRC writes a float's shortest text, which reads back to the same float; the others the double's.
        const double rel = largestRelativeDifference(t, back->trial);
        if (std::string(id) == "trc") {
            EXPECT_LE(rel, 6e-8) << id;
        } else {
            EXPECT_EQ(rel, 0.0) << id;
        }
        std::remove(path.c_str());
    }
}

TEST(ExportPrecision, SeventeenDigitsReadBackExactly)
{
    const Trial& t = floatTrial();
    for (const char* id : { "trc", "csv" }) {
        WriteOptions o;
        o.precision = 17;
        auto back = readAs(id, writeAs(id, t, o));
        ASSERT_TRUE(back.ok()) << back.error().describe();
        expectSameLayout(t, back->trial, id);
        EXPECT_EQ(largestRelativeDifference(t, back->trial), 0.0) << id;
    }
}

TEST(ExportPrecision, TrcHeaderNamesTheExportedFile)
{
    const Trial& t = floatTrial();
    ASSERT_NE(t.source.path.find("Eb015pr"), std::string::npos);
    const std::string path = tempPath("Eb015pr_filled.trc");
    ASSERT_TRUE(writeTrialFile(t, path).ok());
    const std::string first = lines(slurpFile(path)).at(0);
    EXPECT_EQ(first, "PathFileType\t4\t(X/Y/Z)\ttrajfill-precision-Eb015pr_filled.trc");
    std::remove(path.c_str());
    // Written to memory with no file name, the header names the source, as a TRC.
    EXPECT_EQ(lines(writeAs("trc", t)).at(0), "PathFileType\t4\t(X/Y/Z)\tEb015pr.trc");
}
