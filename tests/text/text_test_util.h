// SPDX-License-Identifier: GPL-3.0-or-later
// Helpers for the text-format tests: read fixtures, call one reader, count missing samples.
#pragma once

#include <trajfill/io/formats.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <functional>
#include <gtest/gtest.h>
#include <iterator>
#include <span>
#include <string>
#include <trial_builders.h>
#include <vector>

namespace trajfill::test {

inline std::string textFixture(const std::string& name)
{
    return std::string(TRAJFILL_TEST_DATA_DIR) + "/text/" + name;
}

inline std::string sharedData(const std::string& rel)
{
    return std::string(TRAJFILL_SHARED_DATA_DIR) + "/" + rel;
}

inline bool haveShared()
{
    return std::filesystem::is_directory(TRAJFILL_SHARED_DATA_DIR);
}

inline std::vector<std::byte> fileBytes(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    std::vector<char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<std::byte> out(data.size());
    std::transform(data.begin(), data.end(), out.begin(), [](char c) { return static_cast<std::byte>(c); });
    return out;
}

inline std::span<const std::byte> asBytes(const std::string& s)
{
    return { reinterpret_cast<const std::byte*>(s.data()), s.size() };
}

inline const TrialFormat& format(const std::string& id)
{
    const TrialFormat* f = builtinFormats().find(id);
    if (!f)
        throw std::runtime_error("no format " + id);
    return *f;
}

/// Parse text with one reader.
inline Result<ReadOutcome> readAs(
    const std::string& id, const std::string& text, const std::string& name = "test-input")
{
    return format(id).read(asBytes(text), name, {});
}

inline std::string writeAs(const std::string& id, const Trial& t, const WriteOptions& o = {})
{
    std::vector<std::byte> out;
    auto st = format(id).write(t, out, o);
    EXPECT_TRUE(st.ok()) << (st.ok() ? "" : st.error().describe());
    return std::string(reinterpret_cast<const char*>(out.data()), out.size());
}

inline std::size_t missingSamples(const Trial& t, std::size_t markers = static_cast<std::size_t>(-1))
{
    std::size_t n = 0;
    for (std::size_t m = 0; m < t.markers.size() && m < markers; ++m)
        n += t.markers[m].traj.frameCount() - t.markers[m].traj.validCount();
    return n;
}

/// A read that worked and was done by reader `id`.
inline ::testing::AssertionResult readBy(const Result<ReadOutcome>& r, const std::string& id)
{
    if (!r.ok())
        return ::testing::AssertionFailure() << r.error().describe();
    if (r->trial.source.format != id)
        return ::testing::AssertionFailure() << "read as " << r->trial.source.format << ", not " << id;
    return ::testing::AssertionSuccess();
}

/// The trial has exactly these markers, in this order.
inline ::testing::AssertionResult hasLabels(const Trial& t, const std::vector<std::string>& labels)
{
    if (t.markers.size() != labels.size())
        return ::testing::AssertionFailure() << t.markers.size() << " markers, expected " << labels.size();
    for (std::size_t m = 0; m < labels.size(); ++m)
        if (t.markers[m].label != labels[m])
            return ::testing::AssertionFailure()
                << "marker " << m << " is '" << t.markers[m].label << "', expected '" << labels[m] << "'";
    return ::testing::AssertionSuccess();
}

/// Same number of markers and frames (fatal failures), same frame rate and first frame.
inline void expectSameLayout(const Trial& a, const Trial& b, const std::string& what)
{
    ASSERT_EQ(a.markers.size(), b.markers.size()) << what;
    ASSERT_EQ(a.frameCount(), b.frameCount()) << what;
    EXPECT_DOUBLE_EQ(a.frameRate, b.frameRate) << what;
    EXPECT_EQ(a.firstFrame, b.firstFrame) << what;
}

/// Write options for each of these separators, each with both missing-sample styles.
inline std::vector<WriteOptions> separatorAndMissingStyles(const std::vector<const char*>& separators)
{
    std::vector<WriteOptions> all;
    for (const char* sep : separators) {
        for (MissingStyle ms : { MissingStyle::Empty, MissingStyle::Zero }) {
            WriteOptions o;
            o.separator = sep;
            o.missing = ms;
            all.push_back(std::move(o));
        }
    }
    return all;
}

/// Reads text with reader `id` twice: with a progress callback, which must be called at least
/// twice with fractions in [0, 1], and with one that cancels, which must end the read with
/// Cancelled. Returns the first read.
inline Result<ReadOutcome> readWithProgressThenCancel(
    const std::string& id, const std::string& text, const std::string& name)
{
    int calls = 0;
    ReadOptions ro;
    ro.progress = [&](double f) {
        EXPECT_GE(f, 0.0);
        EXPECT_LE(f, 1.0);
        ++calls;
        return true;
    };
    auto r = format(id).read(asBytes(text), name, ro);
    EXPECT_TRUE(r.ok()) << id << ": " << (r.ok() ? std::string() : r.error().describe());
    EXPECT_GE(calls, 2) << id;
    ro.progress = [](double) { return false; };
    auto c = format(id).read(asBytes(text), name, ro);
    EXPECT_FALSE(c.ok()) << id;
    if (!c.ok()) {
        EXPECT_EQ(c.error().code, ErrorCode::Cancelled) << id;
    }
    return r;
}

inline bool hasWarningWith(const ReadOutcome& o, const std::string& needle)
{
    return std::any_of(o.warnings.begin(), o.warnings.end(),
        [&](const std::string& w) { return w.find(needle) != std::string::npos; });
}

} // namespace trajfill::test
