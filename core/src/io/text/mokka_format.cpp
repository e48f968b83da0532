// SPDX-License-Identifier: GPL-3.0-or-later
// Mokka "ASCII / Text files" export (btk::ASCIIFileWriter layout, /work/shared/docs/formats.md):
// optional header (Frame number / First frame / Point frequency / Analog frequency), optional event
// lines, the point block (Time + names, units, axes, rows) and an optional analog block, each section
// ended by an empty line. Any separator string. Missing samples: 0,0,0 (Mokka) or empty cells.
#include "io/formats_private.h"
#include "io/text/text_common.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>

namespace trajfill {

namespace {

using namespace text;

/// The most events a Mokka text file gives a trial (the rest are skipped with a warning).
constexpr std::size_t kMaxEvents = 100000;

bool isAlnum(char c)
{
    return std::isalnum(static_cast<unsigned char>(c)) != 0;
}

/// True when the line starts with the word "Time" (any case) not followed by a letter or digit.
bool startsWithTimeWord(std::string_view line)
{
    std::size_t b = 0;
    while (b < line.size() && line[b] == ' ')
        ++b;
    line.remove_prefix(b);
    return startsWithNoCase(line, "time") && (line.size() == 4 || !isAlnum(line[4]));
}

/// The separator an axes line (S X S Y S Z ...) uses: the text before its first X. Empty if none.
std::string_view axesSeparator(std::string_view line)
{
    const auto p = line.find_first_of("Xx");
    if (p == std::string_view::npos || p == 0 || p > 16)
        return {};
    const auto sep = line.substr(0, p);
    for (char c : sep)
        if (isAlnum(c))
            return {};
    return sep;
}

/// Number of X/Y/Z triplets on an axes line, or 0 when it is not one. Looks at the fields one by
/// one (FieldCursor), so a line of millions of separators costs no memory.
std::size_t axesTriplets(std::string_view line, std::string_view sep)
{
    if (sep.empty())
        return 0;
    const std::string_view used = withoutBlankTail(line, sep);
    FieldCursor c(used, sep);
    const auto first = c.next();
    if (!first || !trim(*first).empty())
        return 0;
    static const char* axes[3] = { "X", "Y", "Z" };
    std::size_t n = 1;
    while (auto f = c.next()) {
        if (!equalsNoCase(trim(*f), axes[(n - 1) % 3]))
            return 0;
        ++n;
    }
    if (n < 4 || (n - 1) % 3 != 0)
        return 0;
    return (n - 1) / 3;
}

struct PointBlock
{
    std::size_t timeLine = 0; ///< index into lines
    std::size_t unitsLine = 0; ///< index, or npos
    std::size_t axesLine = 0;
    std::string sep;
    std::size_t triplets = 0;
};

/// The point block whose Time line is line i, if it is one.
std::optional<PointBlock> pointBlockAt(const std::vector<std::string_view>& lines, std::size_t i)
{
    if (!startsWithTimeWord(lines[i]))
        return std::nullopt;
    for (std::size_t j = i + 1; j <= i + 2 && j < lines.size(); ++j) {
        const auto sep = axesSeparator(lines[j]);
        if (sep.empty())
            continue;
        const std::size_t n = axesTriplets(lines[j], sep);
        if (n == 0)
            continue;
        PointBlock b;
        b.timeLine = i;
        b.unitsLine = j == i + 2 ? i + 1 : std::string_view::npos;
        b.axesLine = j;
        b.sep = std::string(sep);
        b.triplets = n;
        return b;
    }
    // A block of no points, as written for a trial with no markers: "Time" alone, the units line
    // "s", then an axes line that holds only the separator.
    if (i + 2 < lines.size() && equalsNoCase(trim(lines[i]), "time") && equalsNoCase(trim(lines[i + 1]), "s")) {
        const std::string_view axes = lines[i + 2];
        if (!axes.empty() && axes.size() <= 16 && std::none_of(axes.begin(), axes.end(), isAlnum)) {
            PointBlock b;
            b.timeLine = i;
            b.unitsLine = i + 1;
            b.axesLine = i + 2;
            b.sep = std::string(axes);
            b.triplets = 0;
            return b;
        }
    }
    return std::nullopt;
}

/// Find the first point block at or after line `from`.
std::optional<PointBlock> findPointBlock(const std::vector<std::string_view>& lines, std::size_t from)
{
    for (std::size_t i = from; i < lines.size(); ++i)
        if (auto b = pointBlockAt(lines, i))
            return b;
    return std::nullopt;
}

/// Split "Subject_Context_Label" / "Context_Label" / "Label" (Mokka event names).
Event parseEventName(std::string_view name)
{
    static const char* contexts[] = { "Left", "Right", "General" };
    auto isContext = [](std::string_view s) {
        for (const char* c : contexts)
            if (equalsNoCase(s, c))
                return true;
        return false;
    };
    Event e;
    const auto u1 = name.find('_');
    if (u1 != std::string_view::npos) {
        const auto first = name.substr(0, u1);
        const auto rest = name.substr(u1 + 1);
        if (isContext(first) && !rest.empty()) {
            e.context = std::string(first);
            e.label = std::string(rest);
            return e;
        }
        const auto u2 = rest.find('_');
        if (u2 != std::string_view::npos && isContext(rest.substr(0, u2)) && u2 + 1 < rest.size()) {
            e.subject = std::string(first);
            e.context = std::string(rest.substr(0, u2));
            e.label = std::string(rest.substr(u2 + 1));
            return e;
        }
    }
    e.label = std::string(name);
    return e;
}

/// The names on a "Time S name S S ..." line, for a point block of n triplets.
std::vector<std::string> pointNames(std::string_view line, std::string_view sep, std::size_t n)
{
    std::vector<std::string> names;
    names.reserve(n + 1);
    // Each name is followed by two empty cells, so names are separated by three separators in a
    // row; this also keeps names that contain the separator (e.g. a space) whole.
    const std::string head = "Time";
    std::size_t b = 0;
    while (b < line.size() && line[b] == ' ')
        ++b;
    std::string_view rest = line.substr(b + head.size());
    if (rest.substr(0, sep.size()) == sep)
        rest.remove_prefix(sep.size());
    const std::string triple = std::string(sep) + std::string(sep) + std::string(sep);
    std::size_t start = 0;
    for (;;) {
        const auto p = rest.find(triple, start);
        if (p == std::string_view::npos) {
            std::string_view last = rest.substr(start);
            while (last.size() >= sep.size() && last.substr(last.size() - sep.size()) == sep)
                last.remove_suffix(sep.size());
            if (!last.empty() || !names.empty() || start < rest.size())
                names.emplace_back(trim(last));
            break;
        }
        names.emplace_back(trim(rest.substr(start, p - start)));
        start = p + triple.size();
    }
    if (names.size() == n) {
        for (auto& nm : names)
            nm = unescapeLabel(nm);
        return names;
    }
    // Fall back to positions: name k in cell 1 + 3k.
    names.clear();
    FieldCursor c(line, sep);
    c.skip(1);
    for (std::size_t k = 0; k < n; ++k) {
        const auto f = c.next();
        names.push_back(unescapeLabel(f ? trim(*f) : std::string_view {}));
        c.skip(2);
    }
    return names;
}

class MokkaFormat final : public TextFormat
{
public:
    MokkaFormat()
        : TextFormat({ "mokka", "Mokka ASCII / text", { "txt", "csv" }, "text", true })
    {
    }

    int sniff(std::span<const std::byte> head) const override
    {
        LineReader lr(head);
        std::vector<std::string_view> lines;
        while (auto l = lr.next()) {
            lines.push_back(*l);
            if (lines.size() > 400)
                break;
        }
        // The last line of a 4 KiB head may be cut; it still counts for the layout checks.
        if (findPointBlock(lines, 0))
            return 85;
        for (const auto& l : lines) {
            if (isBlank(l))
                continue;
            if (startsWithNoCase(trim(l), "Frame number"))
                return 75;
            break;
        }
        return 0;
    }

    Status write(const Trial& trial, std::vector<std::byte>& out, const WriteOptions& options) const override;

private:
    void parse(std::span<const std::byte> bytes, const ReadOptions& options, Trial& trial,
        std::vector<std::string>& warnings) const override;
};

void MokkaFormat::parse(std::span<const std::byte> bytes, const ReadOptions& options, Trial& trial,
    std::vector<std::string>& warnings) const
{
    Progress progress(options, bytes.size());

    // The lines, as views into the input, in a list sized once (16 bytes a line).
    std::vector<std::string_view> lines;
    {
        const char* text = reinterpret_cast<const char*>(bytes.data());
        const auto lf = static_cast<std::size_t>(std::count(text, text + bytes.size(), '\n'));
        const auto cr = static_cast<std::size_t>(std::count(text, text + bytes.size(), '\r'));
        lines.reserve(std::max(lf, cr) + 1);
        LineReader lr(bytes);
        while (auto l = lr.next())
            lines.push_back(*l);
    }
    const char* const textBegin = reinterpret_cast<const char*>(bytes.data());
    // Byte position after line i, for progress.
    auto endOf = [&](std::size_t i) { return static_cast<std::size_t>(lines[i].data() + lines[i].size() - textBegin); };
    if (lines.empty() || std::all_of(lines.begin(), lines.end(), [](std::string_view l) { return isBlank(l); }))
        fail(ErrorCode::Truncated, 0, "the file is empty");
    auto lineNo = [](std::size_t index) { return static_cast<std::int64_t>(index + 1); };

    std::vector<std::string_view> cells;
    const auto block = findPointBlock(lines, 0);
    if (!block) {
        for (std::size_t i = 0; i < lines.size(); ++i)
            if (startsWithTimeWord(lines[i]))
                fail(ErrorCode::Malformed, lineNo(i),
                    "the Time line is not followed by an axes line (separator, X, Y, Z, ...) within two lines");
        fail(ErrorCode::Malformed, 0,
            "no point block found: a Mokka text file has a line starting with Time and the marker names, "
            "a units line and an X, Y, Z axes line");
    }
    const std::string sep = block->sep;

    // Header and events: everything before the Time line.
    std::optional<double> hdrFrames, hdrFirst, hdrRate, hdrAnalogRate;
    struct EventLine
    {
        std::string name;
        std::vector<double> times;
    };
    std::vector<EventLine> eventLines;
    for (std::size_t i = 0; i < block->timeLine; ++i) {
        if (isBlank(lines[i]))
            continue;
        // Header keys contain spaces, so match them on the line, not on the first cell.
        std::optional<double>* slot = nullptr;
        std::string_view key;
        const std::string_view lt = trim(lines[i]);
        for (auto [k, dst] : { std::pair { "Frame number", &hdrFrames }, std::pair { "First frame", &hdrFirst },
                 std::pair { "Point frequency", &hdrRate }, std::pair { "Analog frequency", &hdrAnalogRate } }) {
            const std::string_view ks(k);
            if (startsWithNoCase(lt, ks) && lt.substr(ks.size(), sep.size()) == sep) {
                slot = dst;
                key = ks;
                break;
            }
        }
        if (slot) {
            const auto value = parseNumber(FieldCursor(lt.substr(key.size() + sep.size()), sep).next().value_or(""));
            if (!value)
                warnings.push_back(
                    "line " + std::to_string(lineNo(i)) + ": '" + std::string(key) + "' has no number; ignored");
            else
                *slot = value;
            continue;
        }
        // An event line: a name (which may itself contain the separator), then times.
        FieldCursor c(lines[i], sep);
        c.skip(1);
        std::optional<std::string_view> firstNum;
        while (auto f = c.next())
            if (parseNumber(*f)) {
                firstNum = f;
                break;
            }
        bool timesOk = firstNum.has_value();
        std::vector<double> times;
        for (auto f = firstNum; timesOk && f; f = c.next()) {
            if (trim(*f).empty())
                continue;
            const auto t = parseNumber(*f);
            if (!t || !std::isfinite(*t))
                timesOk = false;
            else
                times.push_back(*t);
        }
        if (!timesOk || times.empty()) {
            warnings.push_back("line " + std::to_string(lineNo(i))
                + " before the point block is neither a header "
                  "line nor an event line; skipped");
            continue;
        }
        const auto nameEnd = static_cast<std::size_t>(firstNum->data() - lines[i].data()) - sep.size();
        std::string nm(lines[i].substr(0, nameEnd));
        eventLines.push_back({ std::string(trim(nm)), std::move(times) });
    }

    // Point names and units.
    const std::size_t n = block->triplets;
    const std::size_t budget = sampleBudget(bytes.size());
    if (n > budget)
        fail(ErrorCode::Malformed, lineNo(block->axesLine), "too many points for the size of the file");
    const auto names = pointNames(lines[block->timeLine], sep, n);
    trial.markers.reserve(n);
    for (std::size_t k = 0; k < n; ++k)
        addMarker(trial.markers, names[k].empty() ? unlabeledName(k) : names[k]);
    if (block->unitsLine != std::string_view::npos) {
        FieldCursor c(lines[block->unitsLine], sep);
        c.skip(1);
        if (const auto u = c.next(); u && !trim(*u).empty())
            trial.units = std::string(trim(*u));
    }

    // Point rows, until an empty line.
    std::size_t rows = 0, zeroMissing = 0, emptyMissing = 0;
    double firstTime = 0.0, lastTime = 0.0;
    std::size_t i = block->axesLine + 1;
    std::size_t rowsAhead = 0;
    while (i + rowsAhead < lines.size() && !isBlank(lines[i + rowsAhead]) && !startsWithTimeWord(lines[i + rowsAhead]))
        ++rowsAhead;
    rowsAhead = std::min(rowsAhead, budget / std::max<std::size_t>(1, n));
    for (auto& m : trial.markers)
        reserveRows(m.traj, rowsAhead);
    for (; i < lines.size() && !isBlank(lines[i]) && !startsWithTimeWord(lines[i]); ++i) {
        progress.update(endOf(i), lineNo(i));
        FieldCursor cur(lines[i], sep);
        const std::string_view timeCell = cur.next().value_or("");
        const auto time = parseNumber(timeCell);
        if (!time)
            fail(ErrorCode::Malformed, lineNo(i),
                "expected a time in the first cell, found '" + excerpt(timeCell) + "'");
        checkRowBudget(n, rows, budget, lineNo(i), "points");
        const std::size_t used = countFields(withoutBlankTail(lines[i], sep), sep);
        if (used > 1 + 3 * n)
            fail(ErrorCode::Malformed, lineNo(i),
                "this row has " + std::to_string(used) + " cells; the point block has " + std::to_string(n)
                    + " points (" + std::to_string(1 + 3 * n) + " cells)");
        for (std::size_t k = 0; k < n; ++k) {
            double v[3] = { 0, 0, 0 };
            bool ok = true;
            for (std::size_t a = 0; a < 3; ++a) {
                const auto f = cur.next();
                if (!f || isMissingCell(*f)) {
                    ok = false;
                    continue;
                }
                const auto num = parseNumber(*f);
                if (!num)
                    failNotNumber(lineNo(i), "cell", 1 + 3 * k + a, *f);
                v[a] = *num;
            }
            if (ok && v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0 && !std::signbit(v[0]) && !std::signbit(v[1])
                && !std::signbit(v[2])) {
                // Mokka writes a missing sample as 0,0,0; TrajFill writes a valid one as 0,0,-0.
                ok = false;
                ++zeroMissing;
            } else if (!ok) {
                ++emptyMissing; // an absent or empty cell
            }
            appendSample(trial.markers[k].traj, v, ok);
        }
        if (rows == 0)
            firstTime = *time;
        lastTime = *time;
        ++rows;
    }
    trial.setFrameCountHint(rows);

    // Frame rate and first frame: the header when present, else the time column.
    const double timeRate = rateFromTimes(firstTime, lastTime, rows);
    if (hdrRate && std::isfinite(*hdrRate) && *hdrRate > 0) {
        trial.frameRate = *hdrRate;
        if (timeRate > 0 && std::fabs(timeRate - *hdrRate) > 0.01 * *hdrRate)
            warnings.push_back("header Point frequency " + formatRate(*hdrRate) + " Hz disagrees with the Time column ("
                + formatRate(timeRate) + " Hz); using the header");
    } else if (timeRate > 0) {
        trial.frameRate = timeRate;
    } else {
        trial.frameRate = kDefaultRate;
        warnings.push_back("no Point frequency header and too few frames to tell the rate; assuming "
            + formatRate(kDefaultRate) + " Hz");
    }
    if (hdrFirst && std::isfinite(*hdrFirst) && std::fabs(*hdrFirst) < 1e15) {
        trial.firstFrame = static_cast<std::int64_t>(std::llround(*hdrFirst));
    } else if (rows > 0 && std::isfinite(firstTime) && std::fabs(firstTime * trial.frameRate) < 1e15) {
        trial.firstFrame = static_cast<std::int64_t>(std::llround(firstTime * trial.frameRate)) + 1;
    }
    if (hdrFrames && *hdrFrames != static_cast<double>(rows))
        warnings.push_back("header Frame number says " + formatRate(*hdrFrames) + " frames but the point block has "
            + std::to_string(rows) + " rows; using the rows");
    if (rows == 0)
        warnings.emplace_back("the point block has no data rows");

    // Events, at most kMaxEvents (each costs a record of some 140 bytes, from as little as 2 bytes of
    // the file; Mokka writes a handful).
    std::size_t eventCount = 0;
    for (const auto& el : eventLines)
        eventCount += el.times.size();
    if (eventCount > kMaxEvents)
        warnings.push_back("the file lists " + std::to_string(eventCount) + " event times; only the first "
            + std::to_string(kMaxEvents) + " are read");
    trial.events.reserve(std::min(eventCount, kMaxEvents));
    for (const auto& el : eventLines) {
        const Event proto = parseEventName(el.name);
        for (double t : el.times) {
            if (trial.events.size() >= kMaxEvents)
                break;
            Event e = proto;
            e.time = t;
            trial.events.push_back(std::move(e));
        }
    }
    std::stable_sort(
        trial.events.begin(), trial.events.end(), [](const Event& a, const Event& b) { return a.time < b.time; });

    // Further sections: force-plate point blocks (skipped) and the analog block (read).
    bool analogRead = false;
    while (i < lines.size()) {
        while (i < lines.size() && !startsWithTimeWord(lines[i])) {
            if (!isBlank(lines[i])) {
                warnings.push_back("line " + std::to_string(lineNo(i)) + " is outside any block; skipped");
                while (i < lines.size() && !isBlank(lines[i]))
                    ++i;
            }
            ++i;
        }
        if (i >= lines.size())
            break;
        const std::size_t start = i;
        const auto other = pointBlockAt(lines, start);
        if (other) {
            warnings.push_back("a second point block (force-plate quantities) at line " + std::to_string(lineNo(start))
                + " was skipped");
            i = other->axesLine + 1;
            while (i < lines.size() && !isBlank(lines[i]))
                ++i;
            continue;
        }
        if (analogRead) {
            warnings.push_back("a second analog block at line " + std::to_string(lineNo(start)) + " was skipped");
            while (i < lines.size() && !isBlank(lines[i]))
                ++i;
            continue;
        }
        // Analog block: Time S label..., s S unit..., rows.
        AnalogData& an = trial.analog;
        splitOn(lines[start], sep, cells);
        const std::size_t channels = usedCells(cells, 1) - 1;
        for (std::size_t c = 0; c < channels; ++c)
            an.labels.push_back(unescapeLabel(trim(cells[1 + c])));
        i = start + 1;
        if (i < lines.size() && !isBlank(lines[i])) {
            splitOn(lines[i], sep, cells);
            if (!parseNumber(cells[0])) {
                for (std::size_t c = 0; c < channels; ++c)
                    an.units.push_back(unescapeLabel(1 + c < cells.size() ? trim(cells[1 + c]) : std::string_view {}));
                ++i;
            }
        }
        an.units.resize(channels);
        an.channels.assign(channels, {});
        std::size_t analogAhead = 0;
        while (i + analogAhead < lines.size() && !isBlank(lines[i + analogAhead]))
            ++analogAhead;
        analogAhead = std::min(analogAhead, budget / std::max<std::size_t>(1, channels));
        for (auto& ch : an.channels)
            ch.reserve(analogAhead);
        std::size_t samples = 0;
        double aFirst = 0, aLast = 0;
        for (; i < lines.size() && !isBlank(lines[i]); ++i) {
            progress.update(endOf(i), lineNo(i));
            FieldCursor cur(lines[i], sep);
            const std::string_view timeCell = cur.next().value_or("");
            const auto t = parseNumber(timeCell);
            if (!t)
                fail(ErrorCode::Malformed, lineNo(i),
                    "expected a time in the first cell of the analog row, found '" + excerpt(timeCell) + "'");
            if (channels > budget / (samples + 1))
                fail(ErrorCode::Malformed, lineNo(i), "more analog samples than the size of the file can hold");
            for (std::size_t c = 0; c < channels; ++c) {
                float v = std::numeric_limits<float>::quiet_NaN();
                const auto f = cur.next();
                if (f && !isMissingCell(*f)) {
                    const auto num = parseNumber(*f);
                    if (!num)
                        failNotNumber(lineNo(i), "analog cell", 1 + c, *f);
                    v = static_cast<float>(*num);
                }
                an.channels[c].push_back(v);
            }
            if (samples == 0)
                aFirst = *t;
            aLast = *t;
            ++samples;
        }
        double arate = 0;
        if (hdrAnalogRate && std::isfinite(*hdrAnalogRate) && *hdrAnalogRate > 0)
            arate = *hdrAnalogRate;
        else
            arate = rateFromTimes(aFirst, aLast, samples);
        if (arate <= 0 && rows > 0 && samples > 0)
            arate = trial.frameRate * std::round(static_cast<double>(samples) / static_cast<double>(rows));
        an.rate = arate;
        const double ratio = trial.frameRate > 0 && arate > 0 ? arate / trial.frameRate : 0.0;
        an.samplesPerFrame = ratio >= 0.5 && ratio < 1e6 ? static_cast<int>(std::lround(ratio)) : 0;
        analogRead = true;
    }

    trial.source.format = "mokka";
    std::string sepName = sep == "\t" ? "tab" : sep == " " ? "space" : "'" + sep + "'";
    trial.source.detail = sepName + "-separated";
    if (zeroMissing)
        trial.source.detail += ", missing as 0,0,0";
    if (emptyMissing)
        trial.source.detail += ", missing as empty cells";
}

Status MokkaFormat::write(const Trial& trial, std::vector<std::byte>& out, const WriteOptions& options) const
{
    const std::string& S = options.separator;
    if (S.empty())
        return makeError(ErrorCode::InvalidArgument, "the separator is empty");
    for (char c : S)
        if (c == '\n' || c == '\r' || isAlnum(c) || c == '.' || c == '-' || c == '+')
            return makeError(ErrorCode::InvalidArgument,
                "the separator '" + S
                    + "' cannot be used: it must not contain letters, digits, "
                      "'.', '+', '-' or line ends");
    if (auto st = checkFrameNumbers(trial, "Mokka text"); !st)
        return st;
    const int prec = options.precision;
    const std::size_t frames = trial.frameCount();
    const std::size_t nm = trial.markers.size();
    const double rate = trial.frameRate;
    if (!(rate > 0) || !std::isfinite(rate))
        return makeError(ErrorCode::InvalidArgument, "the trial has no frame rate; Mokka text needs a Point frequency");
    const AnalogData& an = trial.analog;
    const double analogRate = an.rate > 0 ? an.rate : rate;

    std::string s;
    s.reserve(4096 + frames * (16 + nm * 30));
    auto num = [&](double v) { appendCoordinateText(s, v, prec); };

    // 1. Header.
    s += "Frame number" + S;
    appendInteger(s, static_cast<std::int64_t>(frames));
    s += "\nFirst frame" + S;
    appendInteger(s, trial.firstFrame);
    s += "\nPoint frequency" + S;
    num(rate);
    s += "\nAnalog frequency" + S;
    num(analogRate);
    s += "\n\n";

    // 2. Events: one line per distinct name, times ascending, lines by first time.
    if (!trial.events.empty()) {
        bool manySubjects = false;
        for (const auto& e : trial.events)
            if (e.subject != trial.events.front().subject)
                manySubjects = true;
        std::vector<std::pair<std::string, std::vector<double>>> groups;
        std::map<std::string, std::size_t> index;
        for (const auto& e : trial.events) {
            std::string nmEv = e.context.empty() ? e.label : e.context + "_" + e.label;
            if (manySubjects && !e.subject.empty())
                nmEv = e.subject + "_" + nmEv;
            auto [it, inserted] = index.emplace(nmEv, groups.size());
            if (inserted)
                groups.push_back({ nmEv, {} });
            groups[it->second].second.push_back(e.time);
        }
        for (auto& g : groups)
            std::sort(g.second.begin(), g.second.end());
        std::stable_sort(groups.begin(), groups.end(),
            [](const auto& a, const auto& b) { return a.second.front() < b.second.front(); });
        for (const auto& g : groups) {
            s += g.first;
            for (double t : g.second) {
                s += S;
                num(t);
            }
            s += '\n';
        }
        s += '\n';
    }

    // 3. Points.
    s += "Time";
    for (const auto& m : trial.markers)
        s += S + escapeLabel(m.label, S) + S + S;
    s += "\ns";
    for (std::size_t m = 0; m < nm; ++m)
        for (int a = 0; a < 3; ++a)
            s += S + trial.units;
    s += '\n';
    for (std::size_t m = 0; m < nm; ++m)
        s += S + "X" + S + "Y" + S + "Z";
    if (nm == 0)
        s += S; // a block of no points: the axes line is the separator alone
    s += '\n';
    Status rows = writeRows(s, frames, options, [&](std::size_t i) {
        num(static_cast<double>(trial.firstFrame - 1 + static_cast<std::int64_t>(i)) / rate);
        for (std::size_t m = 0; m < nm; ++m) {
            const Trajectory& t = trial.markers[m].traj;
            if (writableSample(t, i)) {
                // A valid sample at exactly 0,0,0 would read as Mokka's missing 0,0,0: its z is
                // written as -0 (the same value), which no Mokka missing sample has.
                const bool atOrigin = t.x[i] == 0.0 && t.y[i] == 0.0 && t.z[i] == 0.0 && !std::signbit(t.x[i])
                    && !std::signbit(t.y[i]) && !std::signbit(t.z[i]);
                s += S;
                num(t.x[i]);
                s += S;
                num(t.y[i]);
                s += S;
                if (atOrigin)
                    s += "-0";
                else
                    num(t.z[i]);
            } else if (options.missing == MissingStyle::Zero) {
                s += S + "0" + S + "0" + S + "0";
            } else {
                s += S + S + S;
            }
        }
    });
    if (!rows.ok())
        return rows;
    s += '\n';

    // 4. Analog channels.
    if (an.channelCount() > 0 && !an.channels.empty()) {
        std::size_t samples = an.channels.front().size();
        for (const auto& c : an.channels)
            samples = std::min(samples, c.size());
        s += "Time";
        // Labels and units escaped like the markers' (a line break or separator in one would cut the row).
        for (const auto& l : an.labels)
            s += S + escapeLabel(l, S);
        s += "\ns";
        for (std::size_t c = 0; c < an.channelCount(); ++c)
            s += S + (c < an.units.size() ? escapeLabel(an.units[c], S) : std::string());
        s += '\n';
        const double spf = an.samplesPerFrame > 0 ? an.samplesPerFrame : 1;
        for (std::size_t k = 0; k < samples; ++k) {
            num((static_cast<double>(k) + static_cast<double>(trial.firstFrame - 1) * spf) / analogRate);
            for (std::size_t c = 0; c < an.channels.size() && c < an.channelCount(); ++c) {
                s += S;
                const float v = an.channels[c][k];
                if (std::isfinite(v))
                    num(static_cast<double>(v));
            }
            s += '\n';
        }
        s += '\n';
    }
    appendBytes(out, s);
    return Ok {};
}

} // namespace

std::unique_ptr<TrialFormat> makeMokkaFormat()
{
    return std::make_unique<MokkaFormat>();
}

} // namespace trajfill
