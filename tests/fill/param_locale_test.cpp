// SPDX-License-Identifier: GPL-3.0-or-later
// ParamValues parses numbers the same whatever the C locale: the editor runs under the user's
// locale (Qt calls setlocale), where strtod would read "0.02" as 0 and stop at the '.'.
#include <trajfill/fill/fill_method.h>

#include <clocale>
#include <cmath>
#include <cstdint>
#include <gtest/gtest.h>
#include <limits>
#include <string>

using namespace trajfill;

namespace {

ParamValues one(const std::string& value)
{
    ParamValues p;
    p.set("v", value);
    return p;
}

void expectDotParsing()
{
    EXPECT_DOUBLE_EQ(one("0.02").number("v", 9.0), 0.02);
    EXPECT_DOUBLE_EQ(one("-1.5").number("v", 9.0), -1.5);
    EXPECT_DOUBLE_EQ(one("+0.25").number("v", 9.0), 0.25);
    EXPECT_DOUBLE_EQ(one("2.5e-3").number("v", 9.0), 0.0025);
    EXPECT_DOUBLE_EQ(one("3").number("v", 9.0), 3.0);
    // Trailing garbage, a decimal comma, empty text and a missing key: the fallback.
    EXPECT_DOUBLE_EQ(one("0.02x").number("v", 9.0), 9.0);
    EXPECT_DOUBLE_EQ(one("0,02").number("v", 9.0), 9.0);
    EXPECT_DOUBLE_EQ(one("").number("v", 9.0), 9.0);
    EXPECT_DOUBLE_EQ(one("+-1").number("v", 9.0), 9.0);
    EXPECT_DOUBLE_EQ(ParamValues {}.number("v", 9.0), 9.0);
    EXPECT_EQ(one("12").integer("v", 7), 12);
    EXPECT_EQ(one("-3").integer("v", 7), -3);
    EXPECT_EQ(one("+4").integer("v", 7), 4);
    EXPECT_EQ(one("12abc").integer("v", 7), 7);
    EXPECT_EQ(one("1.5").integer("v", 7), 7);
    EXPECT_EQ(one("").integer("v", 7), 7);
}

/// Switches LC_NUMERIC to the first installed comma-decimal locale; restores it afterwards.
class CommaLocale : public ::testing::Test
{
protected:
    void SetUp() override
    {
        const char* current = std::setlocale(LC_NUMERIC, nullptr);
        m_saved = current ? current : "C";
        for (const char* name : { "de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "fr_FR.utf8", "nl_NL.UTF-8", "nl_NL.utf8",
                 "es_ES.UTF-8", "it_IT.UTF-8", "ru_RU.UTF-8", "de_DE", "fr_FR", "nl_NL" }) {
            if (std::setlocale(LC_NUMERIC, name) && std::string(std::localeconv()->decimal_point) == ",") {
                m_active = name;
                return;
            }
        }
        std::setlocale(LC_NUMERIC, m_saved.c_str());
        GTEST_SKIP() << "no comma-decimal locale is installed (tried de_DE.UTF-8, fr_FR.UTF-8, nl_NL.UTF-8, ...; "
                        "see `locale -a`). scripts/deps.sh generates de_DE.UTF-8.";
    }
    void TearDown() override { std::setlocale(LC_NUMERIC, m_saved.c_str()); }

    std::string m_saved, m_active;
};

} // namespace

TEST(ParamParsing, NumbersAndIntegersInTheCLocale)
{
    expectDotParsing();
}

TEST_F(CommaLocale, NumbersParseWithADotUnderACommaDecimalLocale)
{
    // The locale is really in force: the C library itself now reads "0.02" only up to the '.'.
    ASSERT_EQ(std::string(std::localeconv()->decimal_point), ",") << m_active;
    SCOPED_TRACE("LC_NUMERIC=" + m_active);
    expectDotParsing();
}

TEST_F(CommaLocale, BuiltinDefaultsParseUnderACommaDecimalLocale)
{
    // Every Double default of every built-in method is read back as written, not as the fallback.
    for (const auto& m : builtinFillMethods().methods())
        for (const auto& spec : m->parameters()) {
            if (spec.kind != ParamSpec::Kind::Double || spec.defaultValue.empty())
                continue;
            const double nan = std::numeric_limits<double>::quiet_NaN();
            const double v = one(spec.defaultValue).number("v", nan);
            EXPECT_FALSE(std::isnan(v)) << m->id() << " " << spec.key << "=" << spec.defaultValue;
            EXPECT_GE(v, spec.min) << m->id() << " " << spec.key;
            EXPECT_LE(v, spec.max) << m->id() << " " << spec.key;
        }
}
