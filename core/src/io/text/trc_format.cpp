// SPDX-License-Identifier: GPL-3.0-or-later
// TRC (OpenSim / Motion Analysis / Mokka export), "PathFileType 4 (X/Y/Z)".
// Layout (docs/text-formats.md): 3 header lines (PathFileType; the 8 header keys; their values),
// the Frame#/Time/marker-names line, the X1 Y1 Z1 ... line, an optional empty line, then one row
// per frame: frame number, time, x y z per marker. Missing samples are empty fields.
#include "io/formats_private.h"
#include "io/text/text_common.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>

namespace trajfill {

namespace {

using namespace text;

class TrcFormat final : public TextFormat
{
public:
    TrcFormat()
        : TextFormat({ "trc", "TRC (OpenSim / Motion Analysis)", { "trc" }, "TRC", true })
    {
    }

    int sniff(std::span<const std::byte> head) const override
    {
        LineReader lr(head);
        const auto first = lr.next();
        if (!first)
            return 0;
        const std::string_view t = trim(*first);
        if (startsWithNoCase(t, "PathFileType"))
            return 100;
        return 0;
    }

    Status write(const Trial& trial, std::vector<std::byte>& out, const WriteOptions& options) const override;

private:
    void parse(std::span<const std::byte> bytes, const ReadOptions& options, Trial& trial,
        std::vector<std::string>& warnings) const override;
};

void TrcFormat::parse(std::span<const std::byte> bytes, const ReadOptions& options, Trial& trial,
    std::vector<std::string>& warnings) const
{
    LineReader lr(bytes);
    Progress progress(options, bytes.size());

    const auto line1 = lr.next();
    if (!line1 || (isBlank(*line1) && lr.atEnd()))
        fail(ErrorCode::Truncated, 0, "the file is empty; a TRC file starts with a PathFileType line");
    if (!startsWithNoCase(trim(*line1), "PathFileType"))
        fail(ErrorCode::Malformed, 1, "not a TRC file: the first line does not start with PathFileType");

    const char* layout = "a TRC header has 5 lines: PathFileType, the header keys (DataRate CameraRate "
                         "NumFrames ...), their values, Frame#/Time/marker names, X1 Y1 Z1 ...";
    const auto keysLine = lr.next();
    if (!keysLine)
        fail(ErrorCode::Truncated, 1, std::string("the file ends after line 1; ") + layout);
    const auto valuesLine = lr.next();
    if (!valuesLine)
        fail(ErrorCode::Truncated, 2, std::string("the file ends after line 2; ") + layout);

    // The header keys and values: the first kMaxHeaderKeys are kept (a TRC has 8), the rest counted.
    constexpr std::size_t kMaxHeaderKeys = 64;
    std::vector<std::string_view> keys, values;
    auto headerFields = [&](std::string_view line, std::vector<std::string_view>& out) {
        FieldCursor c(line, {});
        std::size_t count = 0;
        while (auto f = c.next())
            if (++count <= kMaxHeaderKeys)
                out.push_back(*f);
        return count;
    };
    const std::size_t keyCount = headerFields(*keysLine, keys);
    const std::size_t valueCount = headerFields(*valuesLine, values);
    if (keys.empty() || !startsWithNoCase(keys.front(), "DataRate"))
        warnings.push_back("TRC line 2 should list the header keys starting with DataRate; it does not");
    if (keyCount != valueCount)
        warnings.push_back("TRC header: line 2 has " + std::to_string(keyCount) + " keys but line 3 has "
            + std::to_string(valueCount) + " values; using those that pair up");
    std::map<std::string, std::string_view> header;
    TextMeta meta;
    meta.format = "trc";
    for (std::size_t i = 0; i < keys.size() && i < values.size(); ++i) {
        header[std::string(keys[i])] = values[i];
        meta.header.emplace_back(std::string(trim(keys[i])), std::string(trim(values[i])));
    }
    {
        // PathFileType 4 (X/Y/Z) name: the fields between the keyword and the file name.
        FieldCursor c(
            *line1, line1->find('\t') != std::string_view::npos ? std::string_view("\t") : std::string_view());
        c.skip(1);
        for (int i = 0; i < 2; ++i)
            if (auto f = c.next(); f && !trim(*f).empty())
                meta.pathFileType.emplace_back(trim(*f));
    }
    auto headerNumber = [&](const char* key) -> std::optional<double> {
        const auto it = header.find(key);
        if (it == header.end())
            return std::nullopt;
        return parseNumber(it->second);
    };

    const auto namesLine = lr.next();
    if (!namesLine)
        fail(ErrorCode::Truncated, 3, std::string("the file ends after line 3; ") + layout);
    if (!startsWithNoCase(trim(*namesLine), "Frame"))
        fail(ErrorCode::Malformed, 4, "expected the Frame# / Time / marker names line");
    const bool tabs = namesLine->find('\t') != std::string_view::npos;
    const std::int64_t namesLineNo = lr.lineNumber();

    // Marker names: normally at fields 2, 5, 8, ... (each name followed by two empty fields).
    // Some writers put them one per field; then take the non-empty fields in order. The line is
    // read twice field by field (never split into a list: a line of millions of tabs costs nothing).
    const std::string_view fieldSep = tabs ? std::string_view("\t") : std::string_view();
    const std::size_t budget = sampleBudget(bytes.size());
    bool aligned = true;
    std::size_t lastNamed = 0, nonEmpty = 0;
    {
        FieldCursor c(*namesLine, fieldSep);
        c.skip(2);
        for (std::size_t i = 2; auto f = c.next(); ++i) {
            if (trim(*f).empty())
                continue;
            if ((i - 2) % 3 != 0)
                aligned = false;
            lastNamed = i;
            ++nonEmpty;
        }
    }
    if (!tabs)
        aligned = false; // space-separated: every field after Time is a name
    const std::size_t nameCount = aligned ? (lastNamed >= 2 ? (lastNamed - 2) / 3 + 1 : 0) : nonEmpty;
    if (nameCount > budget)
        fail(ErrorCode::Malformed, namesLineNo, "too many marker names for the size of the file");
    trial.markers.reserve(nameCount);
    {
        FieldCursor c(*namesLine, fieldSep);
        c.skip(2);
        for (std::size_t i = 2; trial.markers.size() < nameCount; ++i) {
            const auto f = c.next();
            if (!f)
                break;
            const std::string_view name = trim(*f);
            if (aligned ? (i - 2) % 3 != 0 : name.empty())
                continue;
            std::string label = unescapeLabel(name);
            addMarker(trial.markers, label.empty() ? unlabeledName(trial.markers.size()) : std::move(label));
        }
    }

    // The X1 Y1 Z1 line, then optional empty lines.
    if (auto axes = lr.peek(); axes && !isBlank(*axes)) {
        const auto t = trim(*axes);
        if (!t.empty() && (t[0] == 'X' || t[0] == 'x'))
            lr.next();
        else
            warnings.push_back(
                "TRC line " + std::to_string(namesLineNo + 1) + " is not the X1 Y1 Z1 line; reading it as data");
    } else if (!axes) {
        fail(ErrorCode::Truncated, namesLineNo, std::string("the file ends after the marker names; ") + layout);
    }

    const std::size_t namedCount = trial.markers.size();
    // Every trajectory is sized once for the rows the rest of the file can hold (its line ends).
    const std::size_t rowsAhead = lr.linesAhead();
    auto reserveFor = [&](Trajectory& t) {
        reserveRows(t, std::min(rowsAhead, budget / std::max<std::size_t>(1, trial.markers.size())));
    };
    for (auto& m : trial.markers)
        reserveFor(m.traj);

    std::size_t rows = 0;
    std::int64_t firstFrameNo = 0, lastFrameNo = 0;
    double firstTime = 0.0, lastTime = 0.0;
    bool frameJumpWarned = false;
    bool blankInside = false;
    while (auto row = lr.next()) {
        const std::int64_t ln = lr.lineNumber();
        progress.update(lr.position(), ln);
        if (isBlank(*row)) {
            if (rows > 0)
                blankInside = true;
            continue;
        }
        if (blankInside) {
            warnings.push_back("TRC: empty line inside the data before line " + std::to_string(ln) + "; skipped");
            blankInside = false;
        }
        FieldCursor cur(*row, fieldSep);
        const auto f0 = cur.next();
        const auto f1 = f0 ? cur.next() : std::nullopt;
        if (!f1)
            fail(ErrorCode::Malformed, ln,
                "a data row needs Frame#, Time and coordinates; this one has " + std::to_string(f0 ? 1 : 0) + " field");
        const auto frameNo = parseInteger(*f0);
        if (!frameNo)
            fail(ErrorCode::Malformed, ln, "the frame number '" + excerpt(*f0) + "' is not a whole number");
        const auto time = parseNumber(*f1);
        if (!time)
            fail(ErrorCode::Malformed, ln, "the time '" + excerpt(*f1) + "' is not a number");
        // The coordinate fields: those up to the last non-blank one.
        const std::size_t used = std::max<std::size_t>(countFields(withoutBlankTail(*row, fieldSep), fieldSep), 2);
        const std::size_t coords = used - 2;
        const std::size_t triplets = (coords + 2) / 3;
        if (triplets > trial.markers.size()) {
            if (triplets > budget / (rows + 1))
                fail(ErrorCode::Malformed, ln,
                    "this row holds " + std::to_string(triplets)
                        + " coordinate triplets, too many for the size of the file");
            trial.markers.reserve(triplets);
            for (std::size_t m = trial.markers.size(); m < triplets; ++m) {
                addMarker(trial.markers, unlabeledName(m));
                reserveFor(trial.markers.back().traj);
                trial.markers.back().traj.resize(rows);
            }
        }
        checkRowBudget(trial.markers.size(), rows, budget, ln, "markers");
        for (std::size_t m = 0; m < trial.markers.size(); ++m) {
            double v[3] = { 0.0, 0.0, 0.0 };
            bool ok = m < triplets;
            for (std::size_t a = 0; ok && a < 3; ++a) {
                const auto f = cur.next();
                if (!f || isMissingCell(*f)) {
                    ok = false; // the cells after a missing one are not looked at
                    cur.skip(2 - a);
                    break;
                }
                const auto num = parseNumber(*f);
                if (!num)
                    failNotNumber(ln, "field", 2 + 3 * m + a, *f);
                v[a] = *num;
            }
            appendSample(trial.markers[m].traj, v, ok);
        }
        if (rows == 0) {
            firstFrameNo = *frameNo;
            firstTime = *time;
        } else if (*frameNo != lastFrameNo + 1 && !frameJumpWarned) {
            warnings.push_back("TRC: frame numbers are not consecutive at line " + std::to_string(ln) + " ("
                + std::to_string(lastFrameNo) + " then " + std::to_string(*frameNo) + "); rows are read in file order");
            frameJumpWarned = true;
        }
        lastFrameNo = *frameNo;
        lastTime = *time;
        meta.times.push_back(*time);
        ++rows;
    }

    if (trial.markers.size() > namedCount)
        warnings.push_back("TRC: rows hold up to " + std::to_string(trial.markers.size())
            + " coordinate triplets but line 4 names " + std::to_string(namedCount)
            + " markers; the extra ones are named Unlabel#" + std::to_string(namedCount + 1) + " to Unlabel#"
            + std::to_string(trial.markers.size()));
    if (const auto nm = headerNumber("NumMarkers"); nm && *nm != static_cast<double>(namedCount))
        warnings.push_back("TRC header says NumMarkers=" + std::string(header["NumMarkers"]) + " but line 4 names "
            + std::to_string(namedCount) + " markers; using the names and the data");
    if (const auto nf = headerNumber("NumFrames"); nf && *nf != static_cast<double>(rows))
        warnings.push_back("TRC header says NumFrames=" + std::string(header["NumFrames"]) + " but the file holds "
            + std::to_string(rows) + " data rows; using the rows");

    // Frame rate: DataRate, else CameraRate, else from the time column.
    double rate = 0.0;
    for (const char* key : { "DataRate", "CameraRate" }) {
        if (const auto r = headerNumber(key); r && std::isfinite(*r) && *r > 0) {
            rate = *r;
            break;
        }
    }
    if (rate <= 0) {
        rate = rateFromTimes(firstTime, lastTime, rows);
        if (rate > 0)
            warnings.push_back(
                "TRC header has no usable DataRate; frame rate " + formatRate(rate) + " Hz taken from the Time column");
        else {
            rate = kDefaultRate;
            warnings.push_back("TRC header has no usable DataRate and the Time column cannot tell; assuming "
                + formatRate(rate) + " Hz");
        }
    }
    trial.frameRate = rate;
    if (rows > 0)
        trial.firstFrame = firstFrameNo;
    else if (const auto s = headerNumber("OrigDataStartFrame"); s && std::isfinite(*s) && std::fabs(*s) < 1e15)
        trial.firstFrame = static_cast<std::int64_t>(*s);
    if (const auto it = header.find("Units"); it != header.end() && !trim(it->second).empty())
        trial.units = std::string(trim(it->second));
    if (rows == 0)
        warnings.push_back("TRC file has a header but no data rows");
    trial.setFrameCountHint(rows);
    trial.text = std::move(meta);
    trial.source.format = "trc";
    trial.source.detail =
        std::string(tabs ? "tab" : "space") + "-separated, " + std::to_string(namedCount) + " named markers";
}

/// A label as a TRC field: no tabs or line ends inside, never empty.
std::string trcLabel(const std::string& label, std::size_t index)
{
    std::string s;
    for (char c : label)
        s.push_back(c == '\t' || c == '\r' || c == '\n' ? ' ' : c);
    if (trim(s).empty())
        s = "Marker" + std::to_string(index + 1);
    return s;
}

/// A coordinate in fixed notation for every TRC reader, at WriteOptions::precision. Exact: samples
/// that came from a C3D file are floats, and their shortest float text reads back to the same float
/// (and keeps the file small); any other value gets the shortest text that reads back to the same
/// double. With N significant digits: the shortest fixed text of the value rounded to N digits.
void appendCoordinate(std::string& out, double v, bool floatOrigin, int precision)
{
    if (precision > kExactPrecision) {
        appendFixedShortest(out, roundToSignificant(v, precision));
        return;
    }
    const float f = static_cast<float>(v);
    if (floatOrigin && static_cast<double>(f) == v) {
        char buf[128];
        const auto r = std::to_chars(buf, buf + sizeof buf, f, std::chars_format::fixed);
        if (r.ec == std::errc()) {
            out.append(buf, r.ptr);
            return;
        }
    }
    appendFixedShortest(out, v);
}

Status TrcFormat::write(const Trial& trial, std::vector<std::byte>& out, const WriteOptions& options) const
{
    if (!(trial.frameRate > 0) || !std::isfinite(trial.frameRate))
        return makeError(ErrorCode::InvalidArgument, "TRC needs a frame rate (DataRate); this trial has none");
    if (auto st = checkFrameNumbers(trial, "TRC"); !st)
        return st;
    const std::size_t frames = trial.frameCount();
    const std::size_t nm = trial.markers.size();
    std::string s;
    s.reserve(4096 + frames * (24 + nm * 36));

    // The header names the file written; without a name (writes to memory), the source's, as .trc.
    std::string fileName = baseName(options.fileName);
    if (fileName.empty()) {
        fileName = baseName(trial.source.path);
        if (const auto dot = fileName.find_last_of('.'); dot != std::string::npos)
            fileName = fileName.substr(0, dot);
        if (fileName.empty())
            fileName = "trajfill";
        fileName += ".trc";
    }
    fileName = trcLabel(fileName, 0);

    std::string rate;
    appendFixedShortest(rate, trial.frameRate);
    std::string units = trcLabel(trial.units.empty() ? "mm" : trial.units, 0);
    for (char& c : units)
        if (c == ' ')
            c = '_';

    // A trial read from TRC keeps its header: CameraRate, the Orig* fields and any further keys as read; the fields
    // that describe the data (DataRate, NumFrames, NumMarkers, Units) always say what is written.
    const TextMeta* kept = trial.text && trial.text->format == "trc" ? &*trial.text : nullptr;
    auto keptValue = [&](const char* key, const std::string& fallback) {
        if (kept)
            for (const auto& [k, v] : kept->header)
                if (k == key && !v.empty())
                    return trcLabel(v, 0);
        return fallback;
    };
    std::string pathType = "4\t(X/Y/Z)";
    if (kept && kept->pathFileType.size() == 2)
        pathType = trcLabel(kept->pathFileType[0], 0) + "\t" + trcLabel(kept->pathFileType[1], 0);
    s += "PathFileType\t" + pathType + "\t" + fileName + "\n";
    std::vector<std::pair<std::string, std::string>> fields { { "DataRate", rate },
        { "CameraRate", keptValue("CameraRate", rate) }, { "NumFrames", std::to_string(frames) },
        { "NumMarkers", std::to_string(nm) }, { "Units", units }, { "OrigDataRate", keptValue("OrigDataRate", rate) },
        { "OrigDataStartFrame", keptValue("OrigDataStartFrame", std::to_string(trial.firstFrame)) },
        { "OrigNumFrames", keptValue("OrigNumFrames", std::to_string(frames)) } };
    if (kept)
        for (const auto& kv : kept->header) {
            const std::string& k = kv.first; // (not a structured binding: clang 14 cannot capture one)
            const std::string& v = kv.second;
            if (std::none_of(fields.begin(), fields.end(), [&](const auto& f) { return f.first == k; }) && !k.empty())
                fields.emplace_back(trcLabel(k, 0), v.empty() ? std::string("-") : trcLabel(v, 0));
        }
    for (std::size_t i = 0; i < fields.size(); ++i)
        s += (i ? "\t" : "") + fields[i].first;
    s += "\n";
    for (std::size_t i = 0; i < fields.size(); ++i)
        s += (i ? "\t" : "") + fields[i].second;
    s += "\n";
    s += "Frame#\tTime\t";
    for (std::size_t m = 0; m < nm; ++m) {
        const std::string label = escapeLabel(trial.markers[m].label, "\t");
        s += (label.empty() ? "Marker" + std::to_string(m + 1) : label) + "\t\t\t";
    }
    s += "\n\t\t";
    for (std::size_t m = 0; m < nm; ++m) {
        const std::string k = std::to_string(m + 1);
        s += "X" + k + "\tY" + k + "\tZ" + k + "\t";
    }
    s += "\n\n";

    const bool floatOrigin = trial.c3d.has_value();
    const std::vector<double>* times = keptTimes(trial);
    Status rows = writeRows(s, frames, options, [&](std::size_t i) {
        appendInteger(s, trial.firstFrame + static_cast<std::int64_t>(i));
        s += '\t';
        appendFixedShortest(s,
            times ? (*times)[i]
                  : static_cast<double>(trial.firstFrame - 1 + static_cast<std::int64_t>(i)) / trial.frameRate);
        s += '\t';
        for (std::size_t m = 0; m < nm; ++m) {
            const Trajectory& t = trial.markers[m].traj;
            if (writableSample(t, i)) {
                appendCoordinate(s, t.x[i], floatOrigin, options.precision);
                s += '\t';
                appendCoordinate(s, t.y[i], floatOrigin, options.precision);
                s += '\t';
                appendCoordinate(s, t.z[i], floatOrigin, options.precision);
                s += '\t';
            } else {
                s += "\t\t\t";
            }
        }
    });
    if (!rows.ok())
        return rows;
    appendBytes(out, s);
    return Ok {};
}

} // namespace

std::unique_ptr<TrialFormat> makeTrcFormat()
{
    return std::make_unique<TrcFormat>();
}

} // namespace trajfill
