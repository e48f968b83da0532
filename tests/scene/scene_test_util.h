// SPDX-License-Identifier: GPL-3.0-or-later
// Loading the real files the scene tests use.
#pragma once

#include <trajfill/io/formats.h>
#include <trajfill/model/trial.h>

#include <filesystem>
#include <gtest/gtest.h>
#include <optional>
#include <string>

namespace scene_test {

inline const std::filesystem::path kSamples = TRAJFILL_SAMPLES_DIR;
inline const std::filesystem::path kTestData = TRAJFILL_TEST_DATA_DIR;
inline const std::filesystem::path kShared = TRAJFILL_SHARED_DATA_DIR;

/// The trial in a committed file (the test fails if it cannot be read).
inline trajfill::Trial load(const std::filesystem::path& path)
{
    auto r = trajfill::readTrialFile(path.string());
    EXPECT_TRUE(r.ok()) << path << ": " << (r ? std::string() : r.error().describe());
    return r ? std::move(r).value().trial : trajfill::Trial {};
}

/// The trial in a file of the shared data set, or nothing when that set is absent.
inline std::optional<trajfill::Trial> loadShared(const std::string& relative)
{
    const auto path = kShared / relative;
    if (!std::filesystem::exists(path))
        return std::nullopt;
    return load(path);
}

} // namespace scene_test
