// SPDX-License-Identifier: GPL-3.0-or-later
#include "io/c3d/c3d_params.h"

#include "io/c3d/c3d_numbers.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <optional>

namespace trajfill::io::c3d {

namespace {

std::string trimRight(std::string s)
{
    while (
        !s.empty() && (s.back() == ' ' || s.back() == '\0' || s.back() == '\t' || s.back() == '\r' || s.back() == '\n'))
        s.pop_back();
    return s;
}

std::string suffixName(std::string_view base, std::size_t index)
{
    std::string n(base);
    if (index > 0)
        n += std::to_string(index + 1);
    return n;
}

// Pieces of a string list that fit C3D's limits: dims are bytes (<= 255 strings) and an item's
// offset word is signed 16-bit (data well under 32 KiB).
std::vector<std::pair<std::size_t, std::size_t>> chunksOf(const std::vector<std::string>& values, std::size_t width)
{
    std::vector<std::pair<std::size_t, std::size_t>> out;
    const std::size_t perChunk =
        std::max<std::size_t>(1, std::min<std::size_t>(255, 32000 / std::max<std::size_t>(1, width)));
    for (std::size_t b = 0; b < values.size(); b += perChunk)
        out.emplace_back(b, std::min(values.size(), b + perChunk));
    if (out.empty())
        out.emplace_back(0, 0);
    return out;
}

} // namespace

bool sameName(std::string_view a, std::string_view b)
{
    if (a.size() != b.size())
        return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (std::toupper(static_cast<unsigned char>(a[i])) != std::toupper(static_cast<unsigned char>(b[i])))
            return false;
    return true;
}

int findGroupId(const Items& items, std::string_view group)
{
    for (const auto& it : items)
        if (it.isGroup && sameName(it.name, group))
            return it.groupId;
    return 0;
}

const Item* findParam(const Items& items, std::string_view group, std::string_view name)
{
    const int g = findGroupId(items, group);
    if (g == 0)
        return nullptr;
    for (const auto& it : items)
        if (!it.isGroup && it.groupId == g && sameName(it.name, name))
            return &it;
    return nullptr;
}

Item* findParam(Items& items, std::string_view group, std::string_view name)
{
    return const_cast<Item*>(findParam(static_cast<const Items&>(items), group, name));
}

std::size_t elementCount(const Item& p)
{
    std::size_t n = 1;
    for (auto d : p.dims)
        n *= d;
    return n;
}

std::vector<double> numbers(const Item& p, bool asUnsigned)
{
    std::vector<double> out;
    const auto w = static_cast<std::size_t>(std::abs(p.type));
    if (p.type == -1 || w == 0)
        return out;
    const std::size_t n = std::min(elementCount(p), p.data.size() / w);
    out.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint8_t* q = p.data.data() + i * w;
        if (p.type == 1)
            out.push_back(static_cast<double>(q[0]));
        else if (p.type == 2)
            out.push_back(
                asUnsigned ? static_cast<double>(loadU16(q, Processor::Intel)) : static_cast<double>(intelI16(q)));
        else if (p.type == 4)
            out.push_back(static_cast<double>(intelF32(q)));
    }
    return out;
}

std::optional<double> firstNumber(const Item* p, bool asUnsigned)
{
    if (!p)
        return std::nullopt;
    const auto v = numbers(*p, asUnsigned);
    if (v.empty())
        return std::nullopt;
    return v.front();
}

std::vector<double> numberList(const Items& items, std::string_view group, std::string_view base)
{
    std::vector<double> out;
    for (std::size_t i = 0; i < 1000; ++i) {
        const Item* p = findParam(items, group, suffixName(base, i));
        if (!p)
            break;
        const auto v = numbers(*p);
        out.insert(out.end(), v.begin(), v.end());
    }
    return out;
}

std::vector<std::string> strings(const Item& p)
{
    std::vector<std::string> out;
    if (p.type != -1)
        return out;
    if (p.dims.empty()) {
        if (!p.data.empty())
            out.push_back(trimRight(std::string(p.data.begin(), p.data.begin() + 1)));
        return out;
    }
    const std::size_t width = p.dims[0];
    if (width == 0)
        return out;
    std::size_t count = 1;
    for (std::size_t i = 1; i < p.dims.size(); ++i)
        count *= p.dims[i];
    for (std::size_t s = 0; s < count && (s + 1) * width <= p.data.size(); ++s) {
        const auto* b = reinterpret_cast<const char*>(p.data.data() + s * width);
        out.push_back(trimRight(std::string(b, width)));
    }
    return out;
}

std::vector<std::string> stringList(const Items& items, std::string_view group, std::string_view base)
{
    std::vector<std::string> out;
    for (std::size_t i = 0; i < 1000; ++i) {
        const Item* p = findParam(items, group, suffixName(base, i));
        if (!p)
            break;
        const auto v = strings(*p);
        out.insert(out.end(), v.begin(), v.end());
    }
    return out;
}

std::string firstString(const Item* p)
{
    if (!p)
        return {};
    const auto v = strings(*p);
    return v.empty() ? std::string() : v.front();
}

std::vector<Event> decodeEvents(const Items& items, const std::vector<std::uint8_t>& header)
{
    std::vector<Event> out;
    if (findGroupId(items, "EVENT") != 0) {
        const auto labels = stringList(items, "EVENT", "LABELS");
        const auto contexts = stringList(items, "EVENT", "CONTEXTS");
        const auto subjects = stringList(items, "EVENT", "SUBJECTS");
        const auto descriptions = stringList(items, "EVENT", "DESCRIPTIONS");
        const auto times = numberList(items, "EVENT", "TIMES");
        std::size_t n = times.size() / 2;
        if (const auto used = firstNumber(findParam(items, "EVENT", "USED"), true); used && *used >= 0.0)
            n = std::min(n, static_cast<std::size_t>(std::min(*used, 1e6)));
        for (std::size_t i = 0; i < n; ++i) {
            Event e;
            e.label = i < labels.size() ? labels[i] : std::string();
            e.context = i < contexts.size() ? contexts[i] : std::string();
            e.subject = i < subjects.size() ? subjects[i] : std::string();
            e.description = i < descriptions.size() ? descriptions[i] : std::string();
            e.time = times[2 * i] * 60.0 + times[2 * i + 1];
            out.push_back(std::move(e));
        }
        if (!out.empty())
            return out;
    }
    // Header events: word 150 = 12345 when 4-character labels are present, word 151 = count,
    // words 153.. = times (float), words 199.. = labels.
    if (header.size() >= 512) {
        const int count = intelI16(header.data() + 300);
        if (count > 0 && count <= 18) {
            for (int i = 0; i < count; ++i) {
                Event e;
                const auto slot = 4 * static_cast<std::size_t>(i);
                e.time = static_cast<double>(intelF32(header.data() + 304 + slot));
                e.label = trimRight(std::string(reinterpret_cast<const char*>(header.data() + 396 + slot), 4));
                if (!std::isfinite(e.time))
                    continue;
                out.push_back(std::move(e));
            }
        }
    }
    return out;
}

namespace {

std::string unescape(const std::string& s)
{
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '%' && i + 2 < s.size()) {
            const auto hex = s.substr(i + 1, 2);
            char* end = nullptr;
            const long v = std::strtol(hex.c_str(), &end, 16);
            if (end == hex.c_str() + 2) {
                out.push_back(static_cast<char>(v));
                i += 2;
                continue;
            }
        }
        out.push_back(s[i]);
    }
    return out;
}

} // namespace

std::vector<FillRecord> decodeFills(const Items& items, std::int64_t firstFrame)
{
    std::vector<FillRecord> out;
    if (findGroupId(items, "TRAJFILL") == 0)
        return out;
    const auto markers = stringList(items, "TRAJFILL", "MARKERS");
    const auto ranges = stringList(items, "TRAJFILL", "RANGES");
    const auto methods = stringList(items, "TRAJFILL", "METHODS");
    const auto params = stringList(items, "TRAJFILL", "PARAMS");
    const auto notes = stringList(items, "TRAJFILL", "NOTES");
    const auto errors = stringList(items, "TRAJFILL", "ERRORS");
    const std::size_t n = std::min(markers.size(), ranges.size());
    for (std::size_t i = 0; i < n; ++i) {
        FillRecord r;
        r.marker = markers[i];
        long long first = 0;
        long long last = -1;
        if (std::sscanf(ranges[i].c_str(), "%lld-%lld", &first, &last) != 2 || last < first)
            continue;
        r.range = { first - firstFrame, last - firstFrame + 1 };
        r.method = i < methods.size() ? methods[i] : std::string();
        r.note = i < notes.size() ? unescape(notes[i]) : std::string();
        if (i < errors.size()) {
            double mean = 0.0, sd = 0.0;
            int tests = 0;
            if (std::sscanf(errors[i].c_str(), "%lf %lf %d", &mean, &sd, &tests) == 3 && tests > 0
                && std::isfinite(mean) && std::isfinite(sd)) {
                r.estimatedErrorMm = mean;
                r.estimatedErrorSdMm = sd;
                r.estimateTests = tests;
            }
        }
        if (i < params.size()) {
            const std::string& p = params[i];
            std::size_t pos = 0;
            while (pos < p.size()) {
                std::size_t end = p.find(';', pos);
                if (end == std::string::npos)
                    end = p.size();
                const std::string kv = p.substr(pos, end - pos);
                const auto eq = kv.find('=');
                if (eq != std::string::npos)
                    r.params[unescape(kv.substr(0, eq))] = unescape(kv.substr(eq + 1));
                pos = end + 1;
            }
        }
        out.push_back(std::move(r));
    }
    return out;
}

namespace {

constexpr int kMaxGroupId = 127; // a group's id is stored as a signed byte, negated

std::optional<int> lowestFreeGroupId(const Items& items)
{
    std::array<bool, kMaxGroupId + 1> used {};
    for (const auto& it : items)
        if (it.groupId >= 1 && it.groupId <= kMaxGroupId)
            used[static_cast<std::size_t>(it.groupId)] = true;
    for (int id = 1; id <= kMaxGroupId; ++id)
        if (!used[static_cast<std::size_t>(id)])
            return id;
    return std::nullopt;
}

} // namespace

ParamEditor::ParamEditor(Items& items)
    : m_items(items)
{
    std::map<int, int> moved;
    for (auto& it : m_items) {
        if (it.groupId >= 1 && it.groupId <= kMaxGroupId)
            continue;
        auto m = moved.find(it.groupId);
        if (m == moved.end()) {
            const auto id = lowestFreeGroupId(m_items);
            if (!id)
                break; // no id left: the items keep theirs and the writer clamps them
            m = moved.emplace(it.groupId, *id).first;
        }
        it.groupId = m->second;
    }
}

int ParamEditor::ensureGroup(std::string_view group, std::string_view description)
{
    if (const int g = findGroupId(m_items, group))
        return g;
    auto id = lowestFreeGroupId(m_items);
    if (!id) {
        // 127 groups from the source file and one more needed: the writer's own groups come first.
        static constexpr std::string_view kWritten[] = { "POINT", "ANALOG", "TRIAL", "EVENT", "TRAJFILL",
            "FORCE_PLATFORM" };
        const auto victim = std::find_if(m_items.rbegin(), m_items.rend(), [&](const Item& it) {
            return it.isGroup && std::none_of(std::begin(kWritten), std::end(kWritten), [&](std::string_view w) {
                return sameName(it.name, w);
            });
        });
        id = victim != m_items.rend() ? victim->groupId : kMaxGroupId;
        if (victim != m_items.rend())
            std::erase_if(m_items, [g = *id](const Item& x) { return x.groupId == g; });
    }
    Item g;
    g.isGroup = true;
    g.groupId = *id;
    g.name = std::string(group);
    g.description = std::string(description);
    m_items.push_back(std::move(g));
    return m_items.back().groupId;
}

std::size_t ParamEditor::insertPosition(int groupId) const
{
    std::size_t pos = m_items.size();
    for (std::size_t i = 0; i < m_items.size(); ++i)
        if (m_items[i].groupId == groupId)
            pos = i + 1;
    return pos;
}

void ParamEditor::set(std::string_view group, std::string_view name, std::int8_t type, std::vector<std::uint8_t> dims,
    std::vector<std::uint8_t> data, std::string_view description)
{
    if (Item* p = findParam(m_items, group, name)) {
        std::size_t n = 1;
        for (auto d : dims)
            n *= d;
        // Same number of values: keep the file's own dimensions ([2] vs [1,2], [] vs [1]).
        if (!(p->type == type && elementCount(*p) == n))
            p->dims = std::move(dims);
        p->type = type;
        p->data = std::move(data);
        if (!description.empty() && p->description.empty())
            p->description = std::string(description);
        return;
    }
    const int g = ensureGroup(group);
    Item p;
    p.groupId = g;
    p.name = std::string(name);
    p.description = std::string(description);
    p.type = type;
    p.dims = std::move(dims);
    p.data = std::move(data);
    m_items.insert(m_items.begin() + static_cast<std::ptrdiff_t>(insertPosition(g)), std::move(p));
}

void ParamEditor::setNumber(
    std::string_view group, std::string_view name, double value, std::int8_t type, std::string_view description)
{
    const Item* old = findParam(m_items, group, name);
    std::int8_t t = type;
    if (old && old->type == 4)
        t = 4;
    else if (old && old->type == 2 && value == std::floor(value) && value >= -32768 && value <= 65535)
        t = 2;
    std::vector<std::uint8_t> data;
    if (t == 2) {
        data.resize(2);
        const auto v = static_cast<std::int64_t>(std::llround(std::clamp(value, -32768.0, 65535.0)));
        storeU16(data.data(), static_cast<std::uint16_t>(v & 0xFFFF));
    } else {
        data.resize(4);
        storeF32(data.data(), static_cast<float>(value));
    }
    // Keep the old dims when it held exactly one value (some writers use dims [1]).
    std::vector<std::uint8_t> dims;
    if (old && old->type == t && elementCount(*old) == 1)
        dims = old->dims;
    set(group, name, t, std::move(dims), std::move(data), description);
}

void ParamEditor::setInts(std::string_view group, std::string_view name, const std::vector<std::int16_t>& values,
    std::string_view description)
{
    std::vector<std::uint8_t> data(values.size() * 2);
    for (std::size_t i = 0; i < values.size(); ++i)
        storeI16(data.data() + 2 * i, values[i]);
    set(group, name, 2, { static_cast<std::uint8_t>(std::min<std::size_t>(values.size(), 255)) }, std::move(data),
        description);
}

void ParamEditor::setFloats(std::string_view group, std::string_view name, const std::vector<float>& values,
    std::vector<std::uint8_t> dims, std::string_view description)
{
    std::vector<std::uint8_t> data(values.size() * 4);
    for (std::size_t i = 0; i < values.size(); ++i)
        storeF32(data.data() + 4 * i, values[i]);
    if (dims.empty())
        dims = { static_cast<std::uint8_t>(std::min<std::size_t>(values.size(), 255)) };
    set(group, name, 4, std::move(dims), std::move(data), description);
}

void ParamEditor::setString(
    std::string_view group, std::string_view name, const std::string& value, std::string_view description)
{
    if (const Item* old = findParam(m_items, group, name);
        old && firstString(old) == value && strings(*old).size() == 1)
        return;
    const std::string v = value.substr(0, 255);
    std::vector<std::uint8_t> data(v.begin(), v.end());
    set(group, name, -1, { static_cast<std::uint8_t>(v.size()) }, std::move(data), description);
}

void ParamEditor::setStringList(std::string_view group, std::string_view base, const std::vector<std::string>& values,
    std::string_view description, bool keepLonger)
{
    if (findParam(m_items, group, base)) {
        const auto old = stringList(m_items, group, base);
        if (old == values)
            return;
        if (keepLonger) {
            // The file's list may be longer (names beyond POINT:USED) or shorter (blank entries
            // left out); what matters is that each value we hold reads back the same.
            bool same = true;
            for (std::size_t i = 0; i < values.size() && same; ++i)
                same = (i < old.size() ? old[i] : std::string()) == values[i];
            if (same)
                return;
        }
    }
    std::size_t width = 1;
    for (const auto& s : values)
        width = std::max(width, std::min<std::size_t>(s.size(), 255));
    // Where the old list stood, so the new one takes its place.
    std::size_t pos = std::string::npos;
    std::string oldDescription;
    bool oldLocked = false;
    for (std::size_t i = 0; i < 1000; ++i) {
        const std::string n = suffixName(base, i);
        const Item* p = findParam(m_items, group, n);
        if (!p)
            break;
        const auto idx = static_cast<std::size_t>(p - m_items.data());
        if (i == 0) {
            oldDescription = p->description;
            oldLocked = p->locked;
        }
        pos = std::min(pos, idx);
        m_items.erase(m_items.begin() + static_cast<std::ptrdiff_t>(idx));
    }
    const int g = ensureGroup(group);
    if (pos == std::string::npos || pos > m_items.size())
        pos = insertPosition(g);
    const auto chunks = chunksOf(values, width);
    for (std::size_t c = 0; c < chunks.size(); ++c) {
        const auto [b, e] = chunks[c];
        Item p;
        p.groupId = g;
        p.name = suffixName(base, c);
        p.description = c == 0 && !oldDescription.empty() ? oldDescription : std::string(description);
        p.locked = c == 0 && oldLocked;
        p.type = -1;
        p.dims = { static_cast<std::uint8_t>(width), static_cast<std::uint8_t>(e - b) };
        p.data.assign(width * (e - b), static_cast<std::uint8_t>(' '));
        for (std::size_t i = b; i < e; ++i) {
            const std::string& s = values[i];
            std::copy_n(
                s.begin(), std::min(width, s.size()), p.data.begin() + static_cast<std::ptrdiff_t>((i - b) * width));
        }
        m_items.insert(m_items.begin() + static_cast<std::ptrdiff_t>(pos + c), std::move(p));
    }
}

void ParamEditor::remove(std::string_view group, std::string_view name)
{
    if (const Item* p = findParam(m_items, group, name))
        m_items.erase(m_items.begin() + (p - m_items.data()));
}

void ParamEditor::removeGroup(std::string_view group)
{
    const int g = findGroupId(m_items, group);
    if (g == 0)
        return;
    std::erase_if(m_items, [g](const Item& it) { return it.groupId == g; });
}

} // namespace trajfill::io::c3d
