// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer entry: feed arbitrary bytes to one reader; it must return (a trial or an error), never crash.
#include <trajfill/gaps/gaps.h>
#include <trajfill/io/formats.h>

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    static const trajfill::TrialFormat* format = trajfill::builtinFormats().find(TRAJFILL_FUZZ_FORMAT);
    const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
    auto r = format->read(bytes, "fuzz-input", {});
    if (r) {
        // Touch what a caller would: gap detection over every marker.
        (void)trajfill::summarizeGaps(r->trial);
    }
    return 0;
}
