// SPDX-License-Identifier: GPL-3.0-or-later
// Large arrays for decoded trials: reserve, have the kernel populate the untouched pages in one
// call (MADV_POPULATE_WRITE, Linux 5.14+; ignored where unsupported), then size. A 200 MB file
// decodes into ~380 MB, ~92,000 pages whose one-by-one first-touch faults were most of the read time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace trajfill::io::c3d {

template <typename T>
void resizeLarge(std::vector<T>& v, std::size_t n)
{
    if (v.capacity() < n) {
        std::vector<T>().swap(v);
        v.reserve(n);
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
        // Fault the pages in with one call instead of one trap per 4 KiB page on first touch.
        const std::size_t bytes = n * sizeof(T);
        constexpr std::uintptr_t kPage = 4096;
        if (bytes >= (std::size_t { 1 } << 20)) {
            const auto p = reinterpret_cast<std::uintptr_t>(v.data());
            const std::uintptr_t b = (p + kPage - 1) & ~(kPage - 1);
            const std::uintptr_t e = (p + bytes) & ~(kPage - 1);
            if (e > b) {
#if defined(MADV_HUGEPAGE)
                // Transparent huge pages (2 MiB) where the kernel offers them on request: 512 times
                // fewer faults and page-table entries for the big coordinate arrays.
                (void)::madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
#endif
                (void)::madvise(reinterpret_cast<void*>(b), e - b, MADV_POPULATE_WRITE);
            }
        }
#endif
    }
    v.resize(n);
}

} // namespace trajfill::io::c3d
