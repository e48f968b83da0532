// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer entry: read arbitrary bytes with any reader, fill the gaps with a fast method, write the trial in
// every format TrajFill writes and read each file back. A write may refuse (a trial the format cannot hold, with
// a message); a file that was written must read back with the same markers, frames and samples (C3D within its
// float storage). Anything else aborts (a finding: an export that loses data).
#include "fuzz_checks.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    trajfill::fuzz::abortOn(trajfill::fuzz::roundTripInputProblem({ reinterpret_cast<const std::byte*>(data), size }));
    return 0;
}
