// SPDX-License-Identifier: GPL-3.0-or-later
// evaluationCsv (trajfill/eval/evaluation_csv.h): the one writer of the evaluation statistics as
// CSV, on a real evaluation of the raw gait trial: columns, numbers, quoting, any locale.
#include <trajfill/eval/evaluation_csv.h>
#include <trajfill/io/formats.h>

#include <charconv>
#include <clocale>
#include <cmath>
#include <gtest/gtest.h>
#include <map>
#include <string>
#include <vector>

using namespace trajfill;

namespace {

const EvalReport& report()
{
    static const EvalReport r = [] {
        auto t = readTrialFile(std::string(TRAJFILL_TEST_DATA_DIR) + "/c3d/gait-raw.c3d");
        EXPECT_TRUE(t.ok()) << (t.ok() ? "" : t.error().describe());
        EvalConfig cfg;
        cfg.markers = { 0, 1 };
        cfg.gapLengths = { 5, 10 };
        cfg.gapsPerLength = 5;
        cfg.keepGapDetails = false;
        cfg.methods = { { "linear", {}, "" },
            { "lagrange", ParamValues(std::map<std::string, std::string> { { "degree", "3" } }), "" } };
        auto e = evaluateFillMethods(t->trial, cfg);
        EXPECT_TRUE(e.ok()) << (e.ok() ? "" : e.error().describe());
        return e.ok() ? *e : EvalReport {};
    }();
    return r;
}

/// RFC 4180 records: fields split on commas outside quotes, "" inside quotes a quote.
std::vector<std::vector<std::string>> parseCsv(const std::string& text)
{
    std::vector<std::vector<std::string>> rows(1, std::vector<std::string>(1));
    bool quoted = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (quoted) {
            if (c == '"' && i + 1 < text.size() && text[i + 1] == '"')
                rows.back().back() += text[++i];
            else if (c == '"')
                quoted = false;
            else
                rows.back().back() += c;
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            rows.back().emplace_back();
        } else if (c == '\n') {
            rows.emplace_back(1);
        } else {
            rows.back().back() += c;
        }
    }
    if (rows.back().size() == 1 && rows.back()[0].empty())
        rows.pop_back();
    return rows;
}

double number(const std::string& s)
{
    double v = std::nan("");
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    EXPECT_TRUE(ec == std::errc() && p == s.data() + s.size()) << "'" << s << "'";
    return v;
}

void expectRowsMatch(const EvalReport& r, const std::vector<std::vector<std::string>>& rows)
{
    ASSERT_EQ(rows.size(), r.stats.size() + 1);
    for (std::size_t i = 0; i < r.stats.size(); ++i) {
        const EvalStats& s = r.stats[i];
        const auto& f = rows[i + 1];
        ASSERT_EQ(f.size(), 12u) << "row " << i + 1;
        EXPECT_EQ(f[0], s.markerLabel);
        EXPECT_EQ(f[1], s.method);
        EXPECT_EQ(f[2], std::to_string(s.gapFrames));
        EXPECT_NEAR(number(f[3]), s.gapMs, 1e-5 * s.gapMs);
        EXPECT_EQ(f[4], std::to_string(s.gaps));
        EXPECT_EQ(f[5], std::to_string(s.failures));
        const double values[] = { s.meanMm, s.rmseMm, s.medianMm, s.p95Mm, s.maxMm };
        for (int k = 0; k < 5; ++k) {
            if (!std::isfinite(values[k])) {
                EXPECT_EQ(f[6 + k], "");
                continue;
            }
            EXPECT_NEAR(number(f[6 + k]), values[k], 5e-6 * std::fabs(values[k]) + 1e-12) << "row " << i + 1;
        }
        EXPECT_EQ(f[11], std::to_string(s.simultaneous));
    }
}

} // namespace

TEST(EvaluationCsv, OneRowPerStatisticWithTheDocumentedColumns)
{
    const EvalReport& r = report();
    ASSERT_EQ(r.stats.size(), 2u * 2u * 2u); // markers x lengths x methods
    const std::string csv = evaluationCsv(r);
    const auto rows = parseCsv(csv);
    ASSERT_FALSE(rows.empty());
    const std::vector<std::string> header { "marker", "method", "gap_frames", "gap_ms", "gaps", "failures", "mean_mm",
        "rmse_mm", "median_mm", "p95_mm", "max_mm", "simultaneous" };
    EXPECT_EQ(rows[0], header);
    EXPECT_EQ(csv.rfind(std::string(kEvaluationCsvHeader) + "\n", 0), 0u);
    expectRowsMatch(r, rows);
    EXPECT_EQ(rows[1][1], "linear");
    EXPECT_EQ(rows[2][1], "lagrange(degree=3)");
}

TEST(EvaluationCsv, QuotesTextFieldsThatNeedIt)
{
    EvalReport r = report();
    r.stats[0].markerLabel = "liu:LANK, left";
    r.stats[1].method = "say \"hi\"";
    r.stats[2].markerLabel = "two\nlines";
    const std::string csv = evaluationCsv(r);
    EXPECT_NE(csv.find("\n\"liu:LANK, left\",linear,"), std::string::npos) << csv;
    EXPECT_NE(csv.find(",\"say \"\"hi\"\"\","), std::string::npos) << csv;
    expectRowsMatch(r, parseCsv(csv));
    EXPECT_EQ(csvField("plain"), "plain");
    EXPECT_EQ(csvField("a\rb"), "\"a\rb\"");
}

TEST(EvaluationCsv, NoFilledGapIsAnEmptyField)
{
    EvalReport r = report();
    r.stats[0].meanMm = std::nan("");
    r.stats[0].maxMm = INFINITY;
    const auto rows = parseCsv(evaluationCsv(r));
    ASSERT_GT(rows.size(), 1u);
    EXPECT_EQ(rows[1][6], "");
    EXPECT_EQ(rows[1][10], "");
    EXPECT_NE(rows[1][7], "");
}

TEST(EvaluationCsv, DecimalPointsUnderACommaDecimalLocale)
{
    const char* current = std::setlocale(LC_NUMERIC, nullptr);
    const std::string saved = current ? current : "C";
    const std::string inC = evaluationCsv(report());
    bool comma = false;
    for (const char* name : { "de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "nl_NL.UTF-8" })
        if (std::setlocale(LC_NUMERIC, name) && std::string(std::localeconv()->decimal_point) == ",") {
            comma = true;
            break;
        }
    if (!comma) {
        std::setlocale(LC_NUMERIC, saved.c_str());
        GTEST_SKIP() << "no comma-decimal locale installed (scripts/deps.sh generates de_DE.UTF-8)";
    }
    const std::string inComma = evaluationCsv(report());
    std::setlocale(LC_NUMERIC, saved.c_str());
    EXPECT_EQ(inComma, inC);
}
