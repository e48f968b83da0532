// SPDX-License-Identifier: GPL-3.0-or-later
// The C3D parameter section as a list of C3dMeta::Item (file order, Intel-order values):
// look-ups and decoding for the reader, edits for the writer.
#pragma once

#include <trajfill/model/c3d_meta.h>
#include <trajfill/model/trial.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace trajfill::io::c3d {

using Item = C3dMeta::Item;
using Items = std::vector<Item>;

/// Case-insensitive equality of C3D names (they are upper case by convention, not always).
bool sameName(std::string_view a, std::string_view b);

/// Id of the named group, or 0.
int findGroupId(const Items& items, std::string_view group);
const Item* findParam(const Items& items, std::string_view group, std::string_view name);
Item* findParam(Items& items, std::string_view group, std::string_view name);

/// Number of elements of a parameter (product of dims; 1 for a scalar).
std::size_t elementCount(const Item& p);

/// Numeric values (int16 signed unless asUnsigned, byte unsigned, float). CHAR gives nothing.
std::vector<double> numbers(const Item& p, bool asUnsigned = false);
std::optional<double> firstNumber(const Item* p, bool asUnsigned = false);
/// Values of GROUP:BASE, GROUP:BASE2, GROUP:BASE3 ... concatenated (C3D's way past 255 entries).
std::vector<double> numberList(const Items& items, std::string_view group, std::string_view base);

/// CHAR values: dims[0] is the string width, the other dims count the strings.
/// Trailing spaces and NULs are trimmed.
std::vector<std::string> strings(const Item& p);
std::vector<std::string> stringList(const Items& items, std::string_view group, std::string_view base);
std::string firstString(const Item* p);

/// Events of the EVENT group, or (when it has none) of the header's event section.
std::vector<Event> decodeEvents(const Items& items, const std::vector<std::uint8_t>& header);
/// Fill provenance from the TRAJFILL group (frames converted to 0-based with firstFrame).
std::vector<FillRecord> decodeFills(const Items& items, std::int64_t firstFrame);

/// Edits of a parameter list that keep every other item where it was.
class ParamEditor
{
public:
    /// Ids outside 1..127 (a damaged file's group -128 reads as 128) move to free ids, so
    /// that every item written keeps its own group and no new group takes an id in use.
    explicit ParamEditor(Items& items);

    /// Id of the group, created (at the end, with the lowest id no item uses) when absent.
    /// When all 127 ids are taken, the last group this editor did not create or find is
    /// dropped with its parameters to make room.
    int ensureGroup(std::string_view group, std::string_view description = {});
    /// Replace the value of GROUP:NAME in place, or add it after the group's last item.
    void set(std::string_view group, std::string_view name, std::int8_t type, std::vector<std::uint8_t> dims,
        std::vector<std::uint8_t> data, std::string_view description = {});
    /// A number, stored in the parameter's existing type when it can hold it, else in `type`.
    void setNumber(std::string_view group, std::string_view name, double value, std::int8_t type,
        std::string_view description = {});
    void setInts(std::string_view group, std::string_view name, const std::vector<std::int16_t>& values,
        std::string_view description = {});
    void setFloats(std::string_view group, std::string_view name, const std::vector<float>& values,
        std::vector<std::uint8_t> dims = {}, std::string_view description = {});
    void setString(
        std::string_view group, std::string_view name, const std::string& value, std::string_view description = {});
    /// A list of strings as BASE, BASE2, ... (each at most 255 strings and 32 KiB), replacing
    /// the old ones in place. Nothing changes when the list already reads back the same.
    /// With keepLonger, a list that starts with `values` and goes on (C3D files often name more
    /// points than POINT:USED) is kept as it is.
    void setStringList(std::string_view group, std::string_view base, const std::vector<std::string>& values,
        std::string_view description = {}, bool keepLonger = false);
    void remove(std::string_view group, std::string_view name);
    /// Remove a group and every parameter in it.
    void removeGroup(std::string_view group);

private:
    std::size_t insertPosition(int groupId) const;
    Items& m_items;
};

} // namespace trajfill::io::c3d
