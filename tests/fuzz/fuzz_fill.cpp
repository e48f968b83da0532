// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer entry: read arbitrary bytes with any reader, then fill every gap with one method chosen by the last
// byte. Every gap must end filled with finite samples that cover exactly its frames, or not filled with a reason;
// no fill may touch a sample outside its gap. Any other outcome aborts (a finding).
#include "fuzz_checks.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    trajfill::fuzz::abortOn(trajfill::fuzz::fillInputProblem({ reinterpret_cast<const std::byte*>(data), size }));
    return 0;
}
