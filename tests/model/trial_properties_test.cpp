// SPDX-License-Identifier: GPL-3.0-or-later
#include "trial_builders.h"

#include <trajfill/io/formats.h>
#include <trajfill/model/trial_properties.h>

#include <filesystem>
#include <gtest/gtest.h>

using namespace trajfill;

TEST(TrialProperties, ApplyKeepsAnalogInStep)
{
    Trial t = test::makeHelix(100, 2, 100.0);
    t.analog.rate = 1000.0;
    t.analog.samplesPerFrame = 10;
    applyProperties(t, { 250.0, "m", 33 });
    EXPECT_EQ(propertiesOf(t), (TrialProperties { 250.0, "m", 33 }));
    EXPECT_DOUBLE_EQ(t.analog.rate, 2500.0);
    EXPECT_EQ(t.toFileFrame(0), 33);
}

TEST(TrialProperties, Validation)
{
    EXPECT_TRUE(validateProperties({ 200.0, "mm", 1 }).empty());
    EXPECT_TRUE(validateProperties({ 0.5, "m", 0 }).empty());
    EXPECT_FALSE(validateProperties({ 0.0, "mm", 1 }).empty());
    EXPECT_FALSE(validateProperties({ -100.0, "mm", 1 }).empty());
    EXPECT_FALSE(validateProperties({ std::nan(""), "mm", 1 }).empty());
    EXPECT_FALSE(validateProperties({ 1e6, "mm", 1 }).empty());
    EXPECT_FALSE(validateProperties({ 100.0, "", 1 }).empty());
    EXPECT_FALSE(validateProperties({ 100.0, "mm mm", 1 }).empty());
    EXPECT_FALSE(validateProperties({ 100.0, "m m", 1 }).empty());
    EXPECT_FALSE(validateProperties({ 100.0, "mm", -1 }).empty());
    EXPECT_FALSE(validateProperties({ 100.0, "mm", 1LL << 40 }).empty());
}

TEST(TrialProperties, SavedByEveryWriter)
{
    // A headerless CSV read at the assumed 100 Hz, corrected to 250 Hz, m, first frame 20:
    // C3D and TRC written and read back keep what the user set.
    const std::string src = std::string(TRAJFILL_TEST_DATA_DIR) + "/text/csv_spaces_nan.txt";
    auto read = readTrialFile(src);
    ASSERT_TRUE(read.ok()) << read.error().describe();
    Trial t = std::move(read->trial);
    const TrialProperties wanted { 250.0, "m", 20 };
    ASSERT_NE(propertiesOf(t), wanted);
    applyProperties(t, wanted);
    const auto dir = std::filesystem::temp_directory_path() / "trajfill_properties_test";
    std::filesystem::create_directories(dir);
    for (const char* format : { "c3d", "trc" }) {
        const std::string out = (dir / (std::string("props.") + format)).string();
        const auto written = writeTrialFile(t, out, format);
        ASSERT_TRUE(written.ok()) << format << ": " << written.error().describe();
        const auto back = readTrialFile(out);
        ASSERT_TRUE(back.ok()) << format << ": " << back.error().describe();
        EXPECT_EQ(propertiesOf(back->trial), wanted) << format;
    }
    std::filesystem::remove_all(dir);
}
