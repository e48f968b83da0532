// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace trajfill {

/// What a C3D file carried beyond the trial model, kept verbatim so that a file read
/// and written back keeps everything that was not edited. Filled in by the C3D reader,
/// used by the C3D writer; other code only reads `processor`, `floatStorage` and `items`.
/// All numbers held here are already converted to Intel order (little-endian IEEE), whatever
/// the processor type of the source file.
struct C3dMeta
{
    enum class Processor : std::uint8_t { Intel = 84, Dec = 85, Mips = 86 };
    Processor processor = Processor::Intel; ///< of the file as read
    bool floatStorage = true; ///< POINT:SCALE < 0
    float pointScale = -1.0f; ///< POINT:SCALE as stored

    /// One parameter-section item (group or parameter) in file order.
    struct Item
    {
        bool isGroup = false;
        bool locked = false;
        int groupId = 0; ///< group: its (positive) id; parameter: owning group id
        std::string name;
        std::string description;
        std::int8_t type = 0; ///< -1 char, 1 byte, 2 int16, 4 float (parameters only)
        std::vector<std::uint8_t> dims;
        std::vector<std::uint8_t> data; ///< value bytes, converted to Intel (little-endian IEEE) order
    };
    std::vector<Item> items;

    std::vector<std::uint8_t> header; ///< the 512-byte header block as read (converted to Intel order)
    std::vector<std::uint8_t> analogRaw; ///< analog samples of every frame, as stored, in Intel order
    int analogWordSize = 0; ///< 2 (int16) or 4 (float) bytes per analog sample
    int analogChannels = 0; ///< channels in analogRaw (ANALOG:USED as read)
    int analogSamplesPerFrame = 0; ///< analog samples per point frame in analogRaw
    std::int64_t frames = 0; ///< point frames read (analogRaw covers these)

    std::string processorName() const; ///< "Intel", "DEC", "MIPS"
};

} // namespace trajfill
