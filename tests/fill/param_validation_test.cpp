// SPDX-License-Identifier: GPL-3.0-or-later
// validateParam / validateParams / validateMarkerParams (trajfill/fill/fill_method.h): the checks
// behind the CLI's --param and the editor's method form, with the CLI's messages, in any locale.
#include <trajfill/fill/fill_method.h>
#include <trajfill/io/formats.h>

#include <clocale>
#include <gtest/gtest.h>
#include <map>
#include <string>

using namespace trajfill;

namespace {

const FillMethod& method(const std::string& id)
{
    const FillMethod* m = builtinFillMethods().find(id);
    if (!m)
        throw std::runtime_error("no method " + id);
    return *m;
}

std::string problem(const std::string& id, const std::string& key, const std::string& value)
{
    const Status st = validateParam(method(id), key, value);
    if (st.ok())
        return "ok";
    EXPECT_EQ(st.error().code, ErrorCode::InvalidArgument);
    return st.error().message;
}

} // namespace

TEST(ValidateParam, AcceptsValuesInRangeOfEachKind)
{
    EXPECT_EQ(problem("lagrange", "degree", "3"), "ok");
    EXPECT_EQ(problem("lagrange", "degree", "+9"), "ok");
    EXPECT_EQ(problem("lagrange2", "split", "more-after"), "ok");
    EXPECT_EQ(problem("kalman", "tol", "0.02"), "ok");
    EXPECT_EQ(problem("kalman", "tol", "2e-3"), "ok");
    EXPECT_EQ(problem("kalman", "edge-correction", "false"), "ok");
    EXPECT_EQ(problem("auto", "average", "on"), "ok");
    EXPECT_EQ(problem("pattern", "donor", "ANY"), "ok"); // markers are checked against a trial
}

TEST(ValidateParam, UnknownKeyNamesTheKeysTheMethodTakes)
{
    EXPECT_EQ(problem("linear", "stride", "2"), "method linear has no parameter 'stride' (it takes none)");
    EXPECT_EQ(
        problem("lagrange2", "degre", "2"), "method lagrange2 has no parameter 'degre' (it takes: stride, split)");
}

TEST(ValidateParam, NumbersOutOfRangeOrNotNumbers)
{
    const std::string degree = "parameter degree must be an integer from 1 to 9";
    EXPECT_EQ(problem("lagrange", "degree", "12"), degree);
    EXPECT_EQ(problem("lagrange", "degree", "0"), degree);
    EXPECT_EQ(problem("lagrange", "degree", ""), degree);
    EXPECT_EQ(problem("lagrange", "degree", "three"), degree);
    // Integer kinds are whole numbers as ParamValues::integer reads them: "5.0" would be read as
    // the default, so it is refused rather than silently ignored.
    EXPECT_EQ(problem("lagrange", "degree", "2.5"), degree);
    EXPECT_EQ(problem("lagrange", "degree", "5.0"), degree);
    const std::string tol = "parameter tol must be a number from 0.0000 to 0.5000";
    EXPECT_EQ(problem("kalman", "tol", "0.6"), tol);
    EXPECT_EQ(problem("kalman", "tol", "nan"), tol);
    EXPECT_EQ(problem("kalman", "tol", "0.1x"), tol);
    EXPECT_EQ(problem("kalman", "tol", "0,1"), tol);
}

TEST(ValidateParam, ChoicesAndFlags)
{
    EXPECT_EQ(
        problem("lagrange2", "split", "sideways"), "parameter split must be one of: average, more-before, more-after");
    EXPECT_EQ(problem("kalman", "edge-correction", "maybe"), "parameter edge-correction must be true or false");
}

TEST(ValidateParam, SameAnswersUnderACommaDecimalLocale)
{
    const char* current = std::setlocale(LC_NUMERIC, nullptr);
    const std::string saved = current ? current : "C";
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
    EXPECT_EQ(problem("kalman", "tol", "0.02"), "ok");
    EXPECT_EQ(problem("kalman", "tol", "0.6"), "parameter tol must be a number from 0.0000 to 0.5000");
    std::setlocale(LC_NUMERIC, saved.c_str());
}

TEST(ValidateParams, ChecksEveryValue)
{
    ParamValues ok({ { "degree", "3" }, { "stride", "2" } });
    EXPECT_TRUE(validateParams(method("lagrange"), ok).ok());
    ParamValues bad({ { "degree", "3" }, { "stride", "99" } });
    const Status st = validateParams(method("lagrange"), bad);
    ASSERT_FALSE(st.ok());
    EXPECT_EQ(st.error().message, "parameter stride must be an integer from 1 to 20");
    EXPECT_TRUE(validateParams(method("linear"), ParamValues {}).ok());
}

TEST(ValidateMarkerParams, NamesMustBeMarkersOfTheTrial)
{
    auto r = readTrialFile(std::string(TRAJFILL_SAMPLES_DIR) + "/PiG_Motion-FlatFoot-Hole.c3d");
    ASSERT_TRUE(r.ok()) << r.error().describe();
    const Trial& t = r->trial;
    EXPECT_TRUE(validateMarkerParams(
        method("pattern"), ParamValues(std::map<std::string, std::string> { { "donor", "LANK" } }), t)
                    .ok());
    EXPECT_TRUE(validateMarkerParams(
        method("pattern"), ParamValues(std::map<std::string, std::string> { { "donor", "auto" } }), t)
                    .ok());
    EXPECT_TRUE(validateMarkerParams(
        method("rigid-body"), ParamValues(std::map<std::string, std::string> { { "donors", "LASI,RASI,LPSI" } }), t)
                    .ok());
    const Status st = validateMarkerParams(
        method("rigid-body"), ParamValues(std::map<std::string, std::string> { { "donors", "LASI,NOPE" } }), t);
    ASSERT_FALSE(st.ok());
    EXPECT_EQ(st.error().code, ErrorCode::InvalidArgument);
    EXPECT_EQ(st.error().message, "parameter donors: no marker named 'NOPE'");
}
