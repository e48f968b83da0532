// SPDX-License-Identifier: GPL-3.0-or-later
// Issue 10: the text readers' memory stays under 3x the decoded trial plus a few MB, however wide
// (many markers) or long (many frames) the file. A dedicated binary: it replaces the global
// operator new / delete to count the bytes held, so the peak of one read is measured exactly and
// without noise from the file mapping or the allocator. Under AddressSanitizer (which brings its
// own operator new) the counting is off and the tests skip.
#include "text_test_util.h"

#include <atomic>
#include <cstdlib>
#include <gtest/gtest.h>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define TRAJFILL_NO_COUNTING 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TRAJFILL_NO_COUNTING 1
#endif
#endif

namespace {

std::atomic<std::size_t> g_current { 0 };
std::atomic<std::size_t> g_peak { 0 };

#ifndef TRAJFILL_NO_COUNTING
// Each block carries its size in a header of max_align_t's size, so delete knows what it frees.
constexpr std::size_t kHeader = alignof(std::max_align_t);

void* countedAlloc(std::size_t n)
{
    void* p = std::malloc(n + kHeader);
    if (!p)
        return nullptr;
    *static_cast<std::size_t*>(p) = n;
    const std::size_t now = g_current.fetch_add(n) + n;
    std::size_t peak = g_peak.load();
    while (now > peak && !g_peak.compare_exchange_weak(peak, now)) { }
    return static_cast<char*>(p) + kHeader;
}

void countedFree(void* q) noexcept
{
    if (!q)
        return;
    void* p = static_cast<char*>(q) - kHeader;
    g_current.fetch_sub(*static_cast<std::size_t*>(p));
    std::free(p);
}
#endif

} // namespace

#ifndef TRAJFILL_NO_COUNTING
void* operator new(std::size_t n)
{
    if (void* p = countedAlloc(n))
        return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t n)
{
    if (void* p = countedAlloc(n))
        return p;
    throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept
{
    return countedAlloc(n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept
{
    return countedAlloc(n);
}
void operator delete(void* p) noexcept
{
    countedFree(p);
}
void operator delete[](void* p) noexcept
{
    countedFree(p);
}
void operator delete(void* p, std::size_t) noexcept
{
    countedFree(p);
}
void operator delete[](void* p, std::size_t) noexcept
{
    countedFree(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept
{
    countedFree(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept
{
    countedFree(p);
}
#endif

using namespace trajfill;
using namespace trajfill::test;

namespace {

/// What the trial itself needs: its marker records, their labels, 3 doubles and a flag per sample.
std::size_t decodedBytes(const Trial& t)
{
    std::size_t n = sizeof(Trial) + t.markers.size() * sizeof(Marker);
    for (const auto& m : t.markers) {
        if (m.label.size() > 15)
            n += m.label.size() + 1;
        n += m.traj.frameCount() * (3 * sizeof(double) + 1);
    }
    return n;
}

struct Measured
{
    std::size_t peak = 0; ///< bytes held at most during the read, beyond what was held before it
    std::size_t decoded = 0;
    std::size_t markers = 0;
    std::size_t frames = 0;
    bool ok = false;
    std::string error;
};

Measured measureRead(const std::string& id, const std::string& text)
{
    Measured out;
    const std::size_t before = g_current.load();
    g_peak.store(before);
    {
        auto r = format(id).read(asBytes(text), "wide-input", {});
        out.peak = g_peak.load() - before;
        out.ok = r.ok();
        if (r) {
            out.decoded = decodedBytes(r->trial);
            out.markers = r->trial.markers.size();
            out.frames = r->trial.frameCount();
        } else {
            out.error = r.error().describe();
        }
    }
    return out;
}

constexpr std::size_t kFixedAllowance = std::size_t { 4 } << 20;

/// Peak under 3x the decoded trial plus 4 MB.
void expectBounded(const std::string& what, const Measured& m, std::size_t fileBytes)
{
    std::cout << "  " << what << ": file " << fileBytes / 1024 << " KiB, " << m.markers << " markers x " << m.frames
              << " frames, decoded " << m.decoded / 1024 << " KiB, peak " << m.peak / 1024 << " KiB ("
              << (m.decoded ? static_cast<double>(m.peak) / static_cast<double>(m.decoded) : 0.0) << "x)\n";
    EXPECT_LE(m.peak, 3 * m.decoded + kFixedAllowance)
        << what << ": peak " << m.peak << " bytes for a decoded trial of " << m.decoded << " bytes";
}

bool skipUnderAsan()
{
#ifdef TRAJFILL_NO_COUNTING
    return true;
#else
    return false;
#endif
}

std::string nexusText(const Trial& t)
{
    std::string s = "Trajectories\n100\n,";
    for (const auto& m : t.markers)
        s += ",Subject:" + m.label + ",,";
    s += "\nFrame,Sub Frame";
    for (std::size_t m = 0; m < t.markers.size(); ++m)
        s += ",X,Y,Z";
    s += "\n,";
    for (std::size_t m = 0; m < t.markers.size(); ++m)
        s += ",mm,mm,mm";
    s += '\n';
    for (std::size_t i = 0; i < t.frameCount(); ++i) {
        s += std::to_string(i + 1) + ",0";
        for (const auto& m : t.markers) {
            if (m.traj.valid[i])
                s += "," + std::to_string(m.traj.x[i]) + "," + std::to_string(m.traj.y[i]) + ","
                    + std::to_string(m.traj.z[i]);
            else
                s += ",,,";
        }
        s += '\n';
    }
    return s;
}

/// Text of each reader's format for a trial of this shape (generated, then freed before measuring).
std::string textFor(const std::string& id, std::size_t frames, std::size_t markers)
{
    Trial t = makeHelix(frames, markers);
    for (std::size_t m = 0; m < markers; m += 3)
        punch(t, m, 0, static_cast<std::int64_t>(frames / 2));
    if (id == "nexus-csv")
        return nexusText(t);
    WriteOptions o;
    o.precision = 7;
    return writeAs(id, t, o);
}

} // namespace

class TextReaderMemory : public ::testing::TestWithParam<const char*>
{
};

TEST_P(TextReaderMemory, WideFileStaysUnderThreeTimesTheDecodedTrial)
{
    if (skipUnderAsan())
        GTEST_SKIP() << "AddressSanitizer replaces operator new: allocations are not counted in this build";
    const std::string id = GetParam();
    const std::string text = textFor(id, 3, 60000);
    const Measured m = measureRead(id, text);
    ASSERT_TRUE(m.ok) << m.error;
    ASSERT_EQ(m.markers, 60000u);
    expectBounded(id + " wide", m, text.size());
}

TEST_P(TextReaderMemory, LongFileStaysUnderThreeTimesTheDecodedTrial)
{
    if (skipUnderAsan())
        GTEST_SKIP() << "AddressSanitizer replaces operator new: allocations are not counted in this build";
    const std::string id = GetParam();
    for (std::size_t markers : { std::size_t { 1 }, std::size_t { 40 } }) {
        const std::size_t frames = 1200000 / markers;
        const std::string text = textFor(id, frames, markers);
        const Measured m = measureRead(id, text);
        ASSERT_TRUE(m.ok) << m.error;
        ASSERT_EQ(m.frames, frames);
        expectBounded(id + " long, " + std::to_string(markers) + " markers", m, text.size());
    }
}

INSTANTIATE_TEST_SUITE_P(
    EveryTextReader, TextReaderMemory, ::testing::Values("trc", "mokka", "nexus-csv", "csv"), [](const auto& p) {
        std::string s = p.param;
        for (char& c : s)
            if (c == '-')
                c = '_';
        return s;
    });

// The file: a TRC whose rows are long runs of tabs. It holds almost nothing, so the
// reader may hold almost nothing beyond the fixed allowance.
TEST(TextReaderMemoryTrc, RowsOfTabsHoldNothing)
{
    if (skipUnderAsan())
        GTEST_SKIP() << "AddressSanitizer replaces operator new: allocations are not counted in this build";
    const std::string tabs(3'000'000, '\t');
    std::string s = "PathFileType\t4\t(X/Y/Z)\tx.trc\n"
                    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n100\t100\t2\t1\tmm\n"
                    "Frame#\tTime\tA"
        + tabs + "\n\t\tX1\tY1\tZ1" + tabs + "\n";
    s += "1\t0\t1\t2\t3" + tabs + "\n2\t0.01\t1\t2\t3" + tabs + "\n";
    const Measured m = measureRead("trc", s);
    ASSERT_TRUE(m.ok) << m.error;
    EXPECT_EQ(m.markers, 1u);
    EXPECT_EQ(m.frames, 2u);
    expectBounded("trc rows of tabs", m, s.size());
}

// A row that holds a value far to the right makes as many unnamed markers: the peak then follows
// the markers made, not the cells looked at.
TEST(TextReaderMemoryTrc, OneFarValueMakesMarkersButNoMore)
{
    if (skipUnderAsan())
        GTEST_SKIP() << "AddressSanitizer replaces operator new: allocations are not counted in this build";
    const std::string tabs(300'000, '\t');
    std::string s = "PathFileType\t4\t(X/Y/Z)\tx.trc\n"
                    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n100\t100\t1\t1\tmm\n"
                    "Frame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n";
    s += "1\t0\t1\t2\t3" + tabs + "7\n";
    const Measured m = measureRead("trc", s);
    ASSERT_TRUE(m.ok) << m.error;
    EXPECT_EQ(m.markers, 100'001u);
    expectBounded("trc one far value", m, s.size());
}

// Rows that end in millions of empty cells (a separator run): the reader looks at the cells one by
// one and holds none of them.
TEST_P(TextReaderMemory, RowsWithLongBlankTailsHoldNothing)
{
    if (skipUnderAsan())
        GTEST_SKIP() << "AddressSanitizer replaces operator new: allocations are not counted in this build";
    const std::string id = GetParam();
    const std::string tail(3'000'000, id == "trc" ? '\t' : ',');
    std::string s;
    if (id == "trc")
        s = "PathFileType\t4\t(X/Y/Z)\tx.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n100\t100\t2\t1\tmm\n"
            "Frame#\tTime\tA\t\t\n\t\tX1\tY1\tZ1\n\n1\t0\t1\t2\t3"
            + tail + "\n2\t0.01\t1\t2\t3" + tail + "\n";
    else if (id == "mokka")
        s = "Time,A,,\ns,mm,mm,mm\n,X,Y,Z\n0,1,2,3" + tail + "\n0.01,1,2,3" + tail + "\n";
    else if (id == "nexus-csv")
        s = "Trajectories\n100\n,,S:A,,\nFrame,Sub Frame,X,Y,Z\n,,mm,mm,mm\n1,0,1,2,3" + tail + "\n2,0,1,2,3" + tail
            + "\n";
    else
        s = "Frame,Time,A_X,A_Y,A_Z\n1,0,1,2,3" + tail + "\n2,0.01,1,2,3" + tail + "\n";
    const Measured m = measureRead(id, s);
    ASSERT_TRUE(m.ok) << m.error;
    EXPECT_EQ(m.markers, 1u);
    EXPECT_EQ(m.frames, 2u);
    expectBounded(id + " rows with blank tails", m, s.size());
}

// An event line of a million times (2 bytes each) would make a million event records of some 140
// bytes: the reader keeps the first 100,000 and says so.
TEST(TextReaderMemoryMokka, HugeEventLineIsCut)
{
    std::string s = "Frame number,2\nFirst frame,1\nPoint frequency,100\nAnalog frequency,100\n\nFoot Strike";
    for (int k = 0; k < 1'000'000; ++k)
        s += ",1";
    s += "\n\nTime,A,,\ns,mm,mm,mm\n,X,Y,Z\n0,1,2,3\n0.01,1,2,3\n\n";
    const std::size_t before = g_current.load();
    g_peak.store(before);
    auto r = format("mokka").read(asBytes(s), "events", {});
    const std::size_t peak = g_peak.load() - before;
    ASSERT_TRUE(r.ok()) << r.error().describe();
    EXPECT_EQ(r->trial.events.size(), 100'000u);
    EXPECT_TRUE(hasWarningWith(*r, "1000000 event times; only the first 100000 are read"));
    if (!skipUnderAsan()) {
        std::cout << "  mokka huge event line: file " << s.size() / 1024 << " KiB, peak " << peak / 1024 << " KiB\n";
        // The times (8 bytes each) and the kept events, nothing per dropped event.
        EXPECT_LE(peak, 1'000'000 * sizeof(double) * 2 + 100'000 * (sizeof(Event) + 64) + kFixedAllowance);
    }
}
