// SPDX-License-Identifier: GPL-3.0-or-later
// C3D number decoding: 16-bit words and 32-bit floats in the three processor encodings
// (C3D User Guide, "processor type"): Intel = little-endian IEEE, DEC = little-endian words
// with VAX-F floats, MIPS = big-endian IEEE. Everything goes through std::memcpy/std::bit_cast.
#pragma once

#include <trajfill/model/c3d_meta.h>

#include <bit>
#include <cstdint>
#include <cstring>

namespace trajfill::io::c3d {

using Processor = C3dMeta::Processor;

inline std::uint16_t loadU16(const std::uint8_t* p, Processor proc)
{
    if (proc == Processor::Mips)
        return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
    return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}

inline std::int16_t loadI16(const std::uint8_t* p, Processor proc)
{
    return static_cast<std::int16_t>(loadU16(p, proc));
}

inline std::uint32_t loadU32Le(const std::uint8_t* p)
{
    return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8)
        | (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

/// A VAX-F float as stored by DEC files: the IEEE bit pattern of the word-swapped value is
/// four times the number (exponent bias 129 vs 127). Exponent 0 is zero in VAX-F.
inline float decodeDecFloat(std::uint32_t le)
{
    const std::uint32_t ieee = (le >> 16) | (le << 16);
    if ((ieee & 0x7F800000u) == 0)
        return 0.0f;
    // Subtract 2 from the exponent (divide by 4) exactly unless the result would be denormal.
    const std::uint32_t exp = (ieee >> 23) & 0xFFu;
    if (exp > 2)
        return std::bit_cast<float>(ieee - (2u << 23));
    return std::bit_cast<float>(ieee) / 4.0f;
}

inline float loadF32(const std::uint8_t* p, Processor proc)
{
    switch (proc) {
    case Processor::Intel: return std::bit_cast<float>(loadU32Le(p));
    case Processor::Dec: return decodeDecFloat(loadU32Le(p));
    case Processor::Mips: {
        const std::uint32_t be = (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16)
            | (static_cast<std::uint32_t>(p[2]) << 8) | static_cast<std::uint32_t>(p[3]);
        return std::bit_cast<float>(be);
    }
    }
    return 0.0f;
}

inline void storeU16(std::uint8_t* p, std::uint16_t v)
{
    p[0] = static_cast<std::uint8_t>(v & 0xFF);
    p[1] = static_cast<std::uint8_t>(v >> 8);
}

inline void storeI16(std::uint8_t* p, std::int16_t v)
{
    storeU16(p, static_cast<std::uint16_t>(v));
}

inline void storeF32(std::uint8_t* p, float v)
{
    const auto u = std::bit_cast<std::uint32_t>(v);
    p[0] = static_cast<std::uint8_t>(u & 0xFF);
    p[1] = static_cast<std::uint8_t>((u >> 8) & 0xFF);
    p[2] = static_cast<std::uint8_t>((u >> 16) & 0xFF);
    p[3] = static_cast<std::uint8_t>(u >> 24);
}

/// Intel (little-endian IEEE) loads, for values already converted.
inline std::int16_t intelI16(const std::uint8_t* p)
{
    return loadI16(p, Processor::Intel);
}

inline float intelF32(const std::uint8_t* p)
{
    return loadF32(p, Processor::Intel);
}

} // namespace trajfill::io::c3d
