// SPDX-License-Identifier: GPL-3.0-or-later
#include "scene/builtin_marker_set_texts.h"

#include <trajfill/model/trial.h>
#include <trajfill/scene/marker_set.h>

#include <algorithm>
#include <cctype>
#include <set>
#include <unordered_set>

namespace trajfill {

namespace {

bool isSpace(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

std::string_view trim(std::string_view s)
{
    while (!s.empty() && isSpace(s.front()))
        s.remove_prefix(1);
    while (!s.empty() && isSpace(s.back()))
        s.remove_suffix(1);
    return s;
}

std::vector<std::string> words(std::string_view s)
{
    std::vector<std::string> out;
    std::size_t i = 0;
    while (i < s.size()) {
        while (i < s.size() && isSpace(s[i]))
            ++i;
        const std::size_t start = i;
        while (i < s.size() && !isSpace(s[i]))
            ++i;
        if (i > start)
            out.emplace_back(s.substr(start, i - start));
    }
    return out;
}

bool equalsIgnoringCase(std::string_view a, std::string_view b)
{
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
        return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
    });
}

std::string defaultId(const std::string& source)
{
    std::string id = source;
    if (const auto slash = id.find_last_of("/\\"); slash != std::string::npos)
        id.erase(0, slash + 1);
    constexpr std::string_view ext = ".markerset";
    if (id.size() > ext.size() && id.compare(id.size() - ext.size(), ext.size(), ext) == 0)
        id.erase(id.size() - ext.size());
    return id;
}

Error lineError(const std::string& source, std::int64_t line, const std::string& what)
{
    Error e = makeError(ErrorCode::Malformed, source + ": line " + std::to_string(line) + ": " + what);
    e.line = line;
    return e;
}

std::pair<int, int> ordered(int a, int b)
{
    return a < b ? std::pair { a, b } : std::pair { b, a };
}

} // namespace

Result<MarkerSet> parseMarkerSet(std::string_view text, const std::string& source, const std::string& id)
{
    MarkerSet set;
    set.id = id.empty() ? defaultId(source) : id;
    std::vector<std::string> declared;
    std::set<std::string> declaredSet;
    std::set<std::pair<std::string, std::string>> linkSet;
    struct PendingNames
    {
        std::int64_t line;
        std::string key;
        std::vector<std::string> names;
    };
    std::vector<PendingNames> toCheck; // link/top/bottom names, checked against marker: lines at the end
    bool haveName = false;

    std::int64_t lineNo = 0;
    std::size_t pos = 0;
    while (pos <= text.size()) {
        std::size_t end = text.find('\n', pos);
        if (end == std::string_view::npos)
            end = text.size();
        std::string_view line = text.substr(pos, end - pos);
        pos = end + 1;
        ++lineNo;
        if (lineNo == 1 && line.size() >= 3 && line.substr(0, 3) == "\xEF\xBB\xBF")
            line.remove_prefix(3); // UTF-8 byte-order mark
        if (const auto hash = line.find('#'); hash != std::string_view::npos)
            line = line.substr(0, hash);
        line = trim(line);
        if (line.empty())
            continue;
        const auto colon = line.find(':');
        if (colon == std::string_view::npos)
            return lineError(source, lineNo,
                "expected 'key: value' (keys: name, description, marker, link, top, bottom), got '" + std::string(line)
                    + "'");
        const std::string key(trim(line.substr(0, colon)));
        const std::string_view value = trim(line.substr(colon + 1));
        if (key == "name" || key == "description") {
            if (value.empty())
                return lineError(source, lineNo, "'" + key + ":' needs a value");
            if (key == "name") {
                if (haveName)
                    return lineError(source, lineNo, "a second 'name:' line; a set has one name");
                set.name = std::string(value);
                haveName = true;
            } else {
                if (!set.description.empty())
                    set.description += ' ';
                set.description += value;
            }
        } else if (key == "marker") {
            const auto names = words(value);
            if (names.empty())
                return lineError(source, lineNo, "'marker:' needs at least one marker label");
            for (const auto& n : names) {
                if (!declaredSet.insert(n).second)
                    return lineError(source, lineNo, "marker '" + n + "' is declared twice");
                declared.push_back(n);
            }
        } else if (key == "link") {
            const auto names = words(value);
            if (names.size() != 2)
                return lineError(source, lineNo,
                    "'link:' joins exactly two markers (one stick per line), got " + std::to_string(names.size()));
            if (names[0] == names[1])
                return lineError(source, lineNo, "'link:' joins '" + names[0] + "' to itself");
            const auto key2 = names[0] < names[1] ? std::pair { names[0], names[1] } : std::pair { names[1], names[0] };
            if (!linkSet.insert(key2).second)
                return lineError(source, lineNo, "link " + names[0] + " - " + names[1] + " is given twice");
            set.links.emplace_back(names[0], names[1]);
            toCheck.push_back({ lineNo, key, names });
        } else if (key == "top" || key == "bottom") {
            auto names = words(value);
            if (names.empty())
                return lineError(source, lineNo, "'" + key + ":' needs at least one marker label");
            auto& dst = key == "top" ? set.top : set.bottom;
            dst.insert(dst.end(), names.begin(), names.end());
            toCheck.push_back({ lineNo, key, std::move(names) });
        } else {
            return lineError(
                source, lineNo, "unknown key '" + key + "' (keys: name, description, marker, link, top, bottom)");
        }
    }

    if (!haveName) {
        Error e = makeError(ErrorCode::Malformed, source + ": no 'name:' line");
        return e;
    }
    if (declared.empty()) {
        // No marker: lines: the set is the labels its links name, in order of first use.
        for (const auto& [a, b] : set.links)
            for (const auto* n : { &a, &b })
                if (declaredSet.insert(*n).second)
                    declared.push_back(*n);
    }
    for (const auto& p : toCheck)
        for (const auto& n : p.names)
            if (!declaredSet.contains(n))
                return lineError(
                    source, p.line, "'" + p.key + ":' names '" + n + "', which no 'marker:' line declares");
    if (declared.empty())
        return makeError(ErrorCode::Malformed, source + ": the set declares no markers");
    set.markers = std::move(declared);
    return set;
}

const std::vector<MarkerSet>& builtinMarkerSets()
{
    static const std::vector<MarkerSet> sets = [] {
        std::vector<MarkerSet> out;
        for (const auto& t : detail::builtinMarkerSetTexts()) {
            auto r = parseMarkerSet(t.text, t.fileName);
            if (r) // the tests check that every built-in set parses
                out.push_back(std::move(r).value());
        }
        std::sort(out.begin(), out.end(), [](const MarkerSet& a, const MarkerSet& b) { return a.id < b.id; });
        return out;
    }();
    return sets;
}

int findSceneMarker(const Trial& trial, const std::string& name)
{
    if (const int m = trial.findMarkerByName(name); m >= 0)
        return m;
    // The same two rules (whole label, then the part after a "subject:" prefix), ignoring ASCII case.
    for (const bool afterPrefix : { false, true }) {
        int found = -1, count = 0;
        for (std::size_t i = 0; i < trial.markers.size(); ++i) {
            std::string_view l = trial.markers[i].label;
            if (afterPrefix) {
                const auto colon = l.rfind(':');
                if (colon == std::string_view::npos)
                    continue;
                l.remove_prefix(colon + 1);
            }
            if (equalsIgnoringCase(l, name)) {
                found = static_cast<int>(i);
                ++count;
            }
        }
        if (count == 1)
            return found;
        if (count > 1)
            return -1; // ambiguous: two subjects, or two labels differing only in case
    }
    return -1;
}

MarkerSetMatch resolveMarkerSet(const MarkerSet& set, const Trial& trial)
{
    MarkerSetMatch m;
    m.setId = set.id;
    m.setName = set.name;
    m.setMarkers = static_cast<int>(set.markers.size());
    std::unordered_set<int> used;
    for (const auto& name : set.markers) {
        const int idx = findSceneMarker(trial, name);
        if (idx >= 0 && used.insert(idx).second)
            ++m.matchedMarkers;
    }
    std::set<std::pair<int, int>> links;
    for (const auto& [a, b] : set.links) {
        const int ia = findSceneMarker(trial, a), ib = findSceneMarker(trial, b);
        if (ia >= 0 && ib >= 0 && ia != ib)
            links.insert(ordered(ia, ib));
    }
    m.links.assign(links.begin(), links.end());
    return m;
}

std::optional<MarkerSetMatch> matchMarkerSet(const std::vector<MarkerSet>& sets, const Trial& trial)
{
    std::optional<MarkerSetMatch> best;
    for (std::size_t s = 0; s < sets.size(); ++s) {
        MarkerSetMatch m = resolveMarkerSet(sets[s], trial);
        m.setIndex = s;
        if (m.matchedMarkers < kMarkerSetMinMarkers || m.fraction() < kMarkerSetMinFraction)
            continue;
        const bool better = !best || m.matchedMarkers > best->matchedMarkers
            || (m.matchedMarkers == best->matchedMarkers && m.fraction() > best->fraction());
        if (better)
            best = std::move(m);
    }
    return best;
}

std::vector<std::pair<int, int>> applyLinkEdits(
    const std::optional<MarkerSetMatch>& match, const LinkEdits& edits, const Trial& trial)
{
    std::set<std::pair<int, int>> links;
    if (match)
        links.insert(match->links.begin(), match->links.end());
    const auto resolve = [&](const LabelPair& p) -> std::optional<std::pair<int, int>> {
        const int a = findSceneMarker(trial, p.first), b = findSceneMarker(trial, p.second);
        if (a < 0 || b < 0 || a == b)
            return std::nullopt;
        return ordered(a, b);
    };
    for (const auto& p : edits.removed)
        if (const auto l = resolve(p))
            links.erase(*l);
    for (const auto& p : edits.added)
        if (const auto l = resolve(p))
            links.insert(*l);
    return { links.begin(), links.end() };
}

} // namespace trajfill
