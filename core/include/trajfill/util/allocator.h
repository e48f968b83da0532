// SPDX-License-Identifier: GPL-3.0-or-later
// Process-wide allocator settings for long fills.
#pragma once

namespace trajfill {

/// Keep freed memory of up to 256 MB in the process and serve blocks under 32 MB from the heap
/// instead of fresh mappings (glibc). A batch fill allocates and frees the same work matrices for
/// every gap; with glibc's defaults each large one is a new mapping the kernel must zero, which
/// cost 40 % of auto's time on a 40,000-frame trial. Call once at program start (the editor and
/// trajfill-cli do); a no-op on other C libraries.
void tuneAllocatorForFills();

} // namespace trajfill
