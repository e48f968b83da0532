// SPDX-License-Identifier: GPL-3.0-or-later
// A count of the work the fill methods do, for tests of how their cost scales.
#pragma once

#include <cstdint>

namespace trajfill {

/// Frames the fill methods running on this thread have scanned or copied since the last reset
/// (training windows, working copies, test-gap searches). The cost of filling one gap must not
/// grow with the trial's length: tests compare this count on a short and a long trial.
std::uint64_t fillFramesVisited();
void resetFillFramesVisited();

namespace fillutil {
/// Called by the methods: add n frames to this thread's count.
void countFrames(std::int64_t n);
} // namespace fillutil

} // namespace trajfill
