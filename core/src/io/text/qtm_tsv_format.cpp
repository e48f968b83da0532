// SPDX-License-Identifier: GPL-3.0-or-later
// Qualisys Track Manager (QTM) TSV, the 3D export (docs/text-formats.md, "Qualisys QTM TSV").
// Layout: tab-separated header lines, each a key and its values (NO_OF_FRAMES, NO_OF_CAMERAS,
// NO_OF_MARKERS, FREQUENCY, NO_OF_ANALOG, ANALOG_FREQUENCY, DESCRIPTION, TIME_STAMP, DATA_INCLUDED,
// EVENT lines, MARKER_NAMES, TRAJECTORY_TYPES, ...), then either a column-header line
// ("Frame Time LASI X LASI Y LASI Z ...") and rows "frame time x y z ...", or (older exports) the
// rows "x y z ..." directly. Missing samples are 0 0 0 or empty cells. 6DOF and 2D exports are refused.
#include "io/formats_private.h"
#include "io/text/text_common.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace trajfill {

namespace {

using namespace text;

constexpr std::string_view kTab = "\t";

/// The first field of a header line when it is a QTM key (capitals, digits and '_', starting with a
/// capital: "NO_OF_FRAMES", "MARKER_NAMES"); empty for a data line or the column-header line.
std::string_view headerKey(std::string_view line)
{
    const auto tab = line.find('\t');
    const std::string_view first = trim(line.substr(0, tab));
    if (first.size() < 2 || first[0] < 'A' || first[0] > 'Z')
        return {};
    for (char c : first)
        if (!((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_'))
            return {};
    return first;
}

/// The fields after the key of a header line.
std::string_view headerValues(std::string_view line)
{
    const auto tab = line.find('\t');
    return tab == std::string_view::npos ? std::string_view() : line.substr(tab + 1);
}

/// The keys that only a QTM TSV header has.
bool isQtmKey(std::string_view key)
{
    for (const char* k : { "NO_OF_FRAMES", "NO_OF_CAMERAS", "NO_OF_MARKERS", "NO_OF_BODIES", "NO_OF_ANALOG",
             "ANALOG_FREQUENCY", "DATA_INCLUDED", "MARKER_NAMES", "BODY_NAMES", "TRAJECTORY_TYPES" })
        if (key == k)
            return true;
    return false;
}

/// The header keys the writer computes from the trial (the others are kept in Trial::text and written back).
bool isComputedKey(std::string_view key)
{
    for (const char* k : { "NO_OF_FRAMES", "NO_OF_MARKERS", "FREQUENCY", "DATA_INCLUDED", "MARKER_NAMES" })
        if (key == k)
            return true;
    return false;
}

/// "LASI X" -> "LASI" for axis 'X'; nullopt when the column is not that axis.
std::optional<std::string_view> axisColumn(std::string_view cell, char axis)
{
    cell = trim(cell);
    if (cell.empty() || (cell.back() != axis && cell.back() != axis - 'A' + 'a'))
        return std::nullopt;
    cell.remove_suffix(1);
    if (cell.empty())
        return cell;
    if (cell.back() != ' ')
        return std::nullopt;
    cell.remove_suffix(1);
    return cell;
}

class QtmTsvFormat final : public TextFormat
{
public:
    QtmTsvFormat()
        : TextFormat({ "qtm-tsv", "Qualisys QTM TSV (3D)", { "tsv" }, "QTM TSV", true })
    {
    }

    /// A header of QTM keys: 95 with two of them among the first lines (6DOF and 2D exports too,
    /// so that their reader refuses them by name rather than another reader misreading them).
    int sniff(std::span<const std::byte> head) const override
    {
        LineReader lr(head);
        int keys = 0, lines = 0;
        while (auto l = lr.next()) {
            if (isBlank(*l))
                continue;
            if (++lines > 40)
                break;
            const auto key = headerKey(*l);
            if (key.empty())
                break;
            if (lines == 1 && !isQtmKey(key) && key != "FREQUENCY")
                return 0;
            if (isQtmKey(key))
                ++keys;
            if (keys >= 2)
                return 95;
        }
        return 0;
    }

    Status write(const Trial& trial, std::vector<std::byte>& out, const WriteOptions& options) const override;

private:
    void parse(std::span<const std::byte> bytes, const ReadOptions& options, Trial& trial,
        std::vector<std::string>& warnings) const override;
};

void QtmTsvFormat::parse(std::span<const std::byte> bytes, const ReadOptions& options, Trial& trial,
    std::vector<std::string>& warnings) const
{
    LineReader lr(bytes);
    Progress progress(options, bytes.size());

    // The header: every line that starts with a key. The first of each key is kept (EVENT: all).
    std::map<std::string, std::pair<std::string_view, std::int64_t>, std::less<>> header;
    std::vector<std::pair<std::string_view, std::int64_t>> eventLines;
    TextMeta meta; // what the writer gives back: the header lines it does not compute, the Time column
    meta.format = "qtm-tsv";
    bool any = false;
    while (auto l = lr.peek()) {
        if (isBlank(*l)) {
            lr.next();
            continue;
        }
        const auto key = headerKey(*l);
        if (key.empty())
            break;
        lr.next();
        any = true;
        if (key == "EVENT") {
            eventLines.emplace_back(headerValues(*l), lr.lineNumber());
            continue;
        }
        const bool first = header.emplace(std::string(key), std::make_pair(headerValues(*l), lr.lineNumber())).second;
        if (first && !isComputedKey(key))
            meta.header.emplace_back(std::string(key), std::string(withoutBlankTail(headerValues(*l), kTab)));
    }
    if (!any) {
        if (lr.lineNumber() == 0 && lr.atEnd())
            fail(ErrorCode::Truncated, 0,
                "the file is empty; a QTM TSV file starts with header lines (NO_OF_FRAMES ...)");
        fail(ErrorCode::Malformed, 1, "not a QTM TSV file: it does not start with header lines such as NO_OF_FRAMES");
    }
    auto value = [&](std::string_view key) -> std::optional<std::string_view> {
        const auto it = header.find(key);
        if (it == header.end())
            return std::nullopt;
        return trim(withoutBlankTail(it->second.first, kTab));
    };
    auto number = [&](std::string_view key) -> std::optional<double> {
        const auto v = value(key);
        if (!v)
            return std::nullopt;
        return parseNumber(FieldCursor(*v, kTab).next().value_or(""));
    };

    // Only the 3D export: a 6DOF (rigid bodies) or 2D (camera) export is refused by name.
    if (const auto d = value("DATA_INCLUDED"); d && !equalsNoCase(*d, "3D")) {
        const std::int64_t ln = header.find("DATA_INCLUDED")->second.second;
        if (equalsNoCase(*d, "6D"))
            fail(ErrorCode::Unsupported, ln,
                "this is a QTM 6DOF export (DATA_INCLUDED 6D: rigid-body positions and rotations); TrajFill reads "
                "the 3D export of marker trajectories (DATA_INCLUDED 3D)");
        if (equalsNoCase(*d, "2D"))
            fail(ErrorCode::Unsupported, ln,
                "this is a QTM 2D export (DATA_INCLUDED 2D: camera image coordinates); TrajFill reads the 3D export "
                "of marker trajectories (DATA_INCLUDED 3D)");
        fail(ErrorCode::Unsupported, ln,
            "DATA_INCLUDED is '" + excerpt(*d) + "'; TrajFill reads the QTM 3D export (DATA_INCLUDED 3D)");
    }
    if (header.count("BODY_NAMES") || header.count("NO_OF_BODIES"))
        fail(ErrorCode::Unsupported, header.count("BODY_NAMES") ? header.find("BODY_NAMES")->second.second : 0,
            "this is a QTM 6DOF export (BODY_NAMES: rigid bodies, not markers); TrajFill reads the 3D export of "
            "marker trajectories");
    const auto namesIt = header.find("MARKER_NAMES");
    if (namesIt == header.end())
        fail(lr.atEnd() ? ErrorCode::Truncated : ErrorCode::Malformed, lr.lineNumber(),
            "no MARKER_NAMES line: not a QTM 3D marker export (a 6DOF, 2D, analog, force or skeleton export is "
            "not read)");

    // Marker names, one per field.
    const std::int64_t namesLine = namesIt->second.second;
    const std::size_t budget = sampleBudget(bytes.size());
    {
        const std::string_view names = withoutBlankTail(namesIt->second.first, kTab);
        if (!names.empty()) {
            FieldCursor c(names, kTab);
            while (auto f = c.next()) {
                std::string label = unescapeLabel(trim(*f));
                if (label.empty())
                    label = unlabeledName(trial.markers.size());
                addMarker(trial.markers, std::move(label));
            }
        }
    }
    const std::size_t n = trial.markers.size();
    if (const auto nm = number("NO_OF_MARKERS"); nm && *nm != static_cast<double>(n))
        warnings.push_back("QTM TSV header says NO_OF_MARKERS " + std::string(*value("NO_OF_MARKERS"))
            + " but MARKER_NAMES (line " + std::to_string(namesLine) + ") names " + std::to_string(n)
            + "; using the names");

    // The column-header line (Frame, Time, "LASI X", ...), when there is one.
    std::size_t offset = 0;
    int frameCol = -1, timeCol = -1;
    if (auto l = lr.peek(); l && !isBlank(*l) && !parseNumber(FieldCursor(*l, kTab).next().value_or(""))
        && !isMissingCell(FieldCursor(*l, kTab).next().value_or(""))) {
        lr.next();
        const std::int64_t ln = lr.lineNumber();
        const std::string_view cols = withoutBlankTail(*l, kTab);
        const std::size_t count = countFields(cols, kTab);
        if (count > 3 * n + 16)
            fail(ErrorCode::Malformed, ln,
                "the column-header line has " + std::to_string(count) + " columns for " + std::to_string(n)
                    + " markers (MARKER_NAMES)");
        FieldCursor c(cols, kTab);
        std::size_t col = 0;
        std::optional<std::string_view> f;
        for (; (f = c.next()); ++col) {
            if (axisColumn(*f, 'X'))
                break;
            const auto t = trim(*f);
            if (equalsNoCase(t, "Frame"))
                frameCol = static_cast<int>(col);
            else if (equalsNoCase(t, "Time"))
                timeCol = static_cast<int>(col);
        }
        offset = col;
        if (frameCol < 0 && timeCol < 0)
            fail(ErrorCode::Malformed, ln,
                "expected the column-header line (Frame, Time, then 'NAME X', 'NAME Y', 'NAME Z' per marker) or a "
                "data row, found '"
                    + excerpt(*l) + "'");
        std::size_t k = 0;
        bool namesDiffer = false;
        for (; f; f = c.next(), ++col) {
            const std::size_t m = (col - offset) / 3;
            const char axis = "XYZ"[(col - offset) % 3];
            const auto stem = axisColumn(*f, axis);
            if (!stem || m >= n)
                fail(ErrorCode::Malformed, ln,
                    "column " + std::to_string(col + 1) + " ('" + excerpt(*f) + "') should be " + std::string(1, axis)
                        + (m >= n ? " of a marker, but MARKER_NAMES names only " + std::to_string(n)
                                  : " of marker " + trial.markers[m].label));
            if (axis == 'X' && !stem->empty() && unescapeLabel(*stem) != trial.markers[m].label)
                namesDiffer = true;
            k = m + 1;
        }
        if ((col - offset) % 3 != 0)
            fail(ErrorCode::Malformed, ln,
                "the X, Y, Z columns do not come in threes (" + std::to_string(col - offset) + " coordinate columns)");
        if (k != n)
            warnings.push_back("QTM TSV line " + std::to_string(ln) + " has columns for " + std::to_string(k)
                + " markers but MARKER_NAMES names " + std::to_string(n) + "; the others are missing in every frame");
        if (namesDiffer)
            warnings.push_back("QTM TSV line " + std::to_string(ln)
                + ": the column names differ from MARKER_NAMES; the markers are named after MARKER_NAMES");
    }

    {
        const std::size_t rowsAhead = std::min(lr.linesAhead(), budget / std::max<std::size_t>(1, n));
        for (auto& m : trial.markers)
            reserveRows(m.traj, rowsAhead);
        if (timeCol >= 0)
            meta.times.reserve(rowsAhead);
    }

    std::size_t rows = 0, zeroSamples = 0;
    std::int64_t firstFrame = 1, lastFrame = 0;
    double firstTime = 0.0, lastTime = 0.0;
    bool jumpWarned = false;
    while (auto row = lr.next()) {
        const std::int64_t ln = lr.lineNumber();
        progress.update(lr.position(), ln);
        if (isBlank(*row))
            continue;
        checkRowBudget(n, rows, budget, ln, "markers");
        const std::string_view used = withoutBlankTail(*row, kTab);
        const std::size_t cells = countFields(used, kTab);
        if (cells > offset + 3 * n)
            fail(ErrorCode::Malformed, ln,
                "this row has " + std::to_string(cells) + " fields; " + std::to_string(n) + " markers need "
                    + std::to_string(offset + 3 * n));
        FieldCursor cur(used, kTab);
        std::int64_t frame = static_cast<std::int64_t>(rows) + 1;
        double time = 0.0;
        bool haveTime = false;
        for (std::size_t c = 0; c < offset; ++c) {
            const std::string_view f = cur.next().value_or("");
            if (static_cast<int>(c) == frameCol) {
                const auto v = parseInteger(f);
                if (!v)
                    fail(ErrorCode::Malformed, ln, "the frame number '" + excerpt(f) + "' is not a whole number");
                frame = *v;
            } else if (static_cast<int>(c) == timeCol) {
                const auto v = parseNumber(f);
                if (!v)
                    fail(ErrorCode::Malformed, ln, "the time '" + excerpt(f) + "' is not a number");
                time = *v;
                haveTime = true;
            }
        }
        for (std::size_t m = 0; m < n; ++m) {
            double v[3] = { 0.0, 0.0, 0.0 };
            bool ok = true;
            for (std::size_t a = 0; a < 3; ++a) {
                const auto f = cur.next();
                if (!f || isMissingCell(trim(*f))) {
                    ok = false;
                    continue;
                }
                const auto num = parseNumber(*f);
                if (!num)
                    failNotNumber(ln, "field", offset + 3 * m + a, *f);
                v[a] = *num;
            }
            // QTM writes a marker it did not see as 0 0 0.
            if (ok && v[0] == 0.0 && v[1] == 0.0 && v[2] == 0.0) {
                ok = false;
                ++zeroSamples;
            }
            appendSample(trial.markers[m].traj, v, ok);
        }
        if (rows == 0) {
            firstFrame = frame;
            firstTime = time;
        } else if (frame != lastFrame + 1 && !jumpWarned) {
            warnings.push_back("QTM TSV: frame numbers are not consecutive at line " + std::to_string(ln) + " ("
                + std::to_string(lastFrame) + " then " + std::to_string(frame) + "); rows are read in file order");
            jumpWarned = true;
        }
        lastFrame = frame;
        if (haveTime)
            lastTime = time;
        if (timeCol >= 0)
            meta.times.push_back(haveTime ? time : std::nan(""));
        ++rows;
    }

    if (const auto nf = number("NO_OF_FRAMES"); nf && *nf != static_cast<double>(rows))
        warnings.push_back("QTM TSV header says NO_OF_FRAMES " + std::string(*value("NO_OF_FRAMES"))
            + " but the file holds " + std::to_string(rows) + " data rows; using the rows");
    if (rows == 0)
        warnings.emplace_back("QTM TSV file has a header but no data rows");

    double rate = 0.0;
    if (const auto r = number("FREQUENCY"); r && std::isfinite(*r) && *r > 0)
        rate = *r;
    if (rate <= 0) {
        rate = timeCol >= 0 ? rateFromTimes(firstTime, lastTime, rows) : 0.0;
        if (rate > 0)
            warnings.push_back("QTM TSV header has no usable FREQUENCY; frame rate " + formatRate(rate)
                + " Hz taken from the Time column");
        else {
            rate = kDefaultRate;
            warnings.push_back("QTM TSV header has no usable FREQUENCY; assuming " + formatRate(rate) + " Hz");
        }
    }

    // EVENT name frame time.
    for (const auto& [values, ln] : eventLines) {
        FieldCursor c(values, kTab);
        const std::string label = unescapeLabel(trim(c.next().value_or("")));
        c.next(); // the frame: the time says the same
        const auto t = parseNumber(c.next().value_or(""));
        if (label.empty() || !t || !std::isfinite(*t)) {
            warnings.push_back(
                "QTM TSV line " + std::to_string(ln) + ": EVENT needs a name, a frame and a time; skipped");
            continue;
        }
        Event e;
        e.label = label;
        e.time = *t;
        trial.events.push_back(std::move(e));
    }

    trial.frameRate = rate;
    trial.firstFrame = firstFrame;
    trial.units = "mm";
    trial.setFrameCountHint(rows);
    trial.source.format = "qtm-tsv";
    trial.text = std::move(meta);
    std::string detail = offset > 0 ? "3D export with Frame/Time columns" : "3D export without Frame/Time columns";
    if (const auto cams = value("NO_OF_CAMERAS"); cams && !cams->empty())
        detail += ", " + std::string(*cams) + " cameras";
    if (const auto ts = value("TIME_STAMP"); ts && !ts->empty()) {
        std::string stamp(ts->substr(0, ts->find('\t')));
        detail += ", recorded " + stamp;
    }
    if (zeroSamples)
        detail += ", " + std::to_string(zeroSamples) + " samples 0 0 0 read as missing";
    trial.source.detail = detail;
}

/// A coordinate in mm at WriteOptions::precision (the shortest exact text by default).
void appendMm(std::string& s, double v, double scale, int precision)
{
    appendCoordinateText(s, v * scale, precision);
}

Status QtmTsvFormat::write(const Trial& trial, std::vector<std::byte>& out, const WriteOptions& options) const
{
    if (!(trial.frameRate > 0) || !std::isfinite(trial.frameRate))
        return makeError(ErrorCode::InvalidArgument, "QTM TSV needs a frame rate (FREQUENCY); this trial has none");
    if (auto st = checkFrameNumbers(trial, "QTM TSV"); !st)
        return st;
    // QTM's 3D export is in millimetres.
    double scale = 1.0;
    if (trial.units == "m")
        scale = 1000.0;
    else if (trial.units == "cm")
        scale = 10.0;
    else if (!trial.units.empty() && trial.units != "mm")
        return makeError(ErrorCode::Unsupported,
            "QTM TSV holds millimetres; this trial's units '" + trial.units + "' cannot be converted");
    if (scale != 1.0 && options.warnings)
        options.warnings->push_back(
            "QTM TSV holds millimetres: the coordinates (" + trial.units + ") were scaled by " + formatRate(scale));

    const std::size_t frames = trial.frameCount();
    const std::size_t nm = trial.markers.size();
    std::string s;
    s.reserve(4096 + frames * (24 + nm * 36));
    std::string rate;
    appendShortest(rate, trial.frameRate);
    // A trial read from QTM TSV gives back its header lines as read (NO_OF_CAMERAS, DESCRIPTION, TIME_STAMP, ...);
    // the lines that describe the data (NO_OF_FRAMES, NO_OF_MARKERS, FREQUENCY, DATA_INCLUDED) say what is written.
    const TextMeta* kept = trial.text && trial.text->format == "qtm-tsv" ? &*trial.text : nullptr;
    auto keptValue = [&](std::string_view key) -> const std::string* {
        if (kept)
            for (const auto& [k, v] : kept->header)
                if (k == key)
                    return &v;
        return nullptr;
    };
    auto headerLine = [&](std::string_view key, const std::string& fallback) {
        const std::string* v = keptValue(key);
        if (!v && fallback.empty())
            return;
        s += key;
        s += '\t';
        s += v ? *v : fallback;
        s += '\n';
    };
    headerLine("NO_OF_FRAMES", std::to_string(frames));
    headerLine("NO_OF_CAMERAS", "0");
    headerLine("NO_OF_MARKERS", std::to_string(nm));
    headerLine("FREQUENCY", rate);
    headerLine("NO_OF_ANALOG", "0");
    headerLine("ANALOG_FREQUENCY", "0");
    headerLine("DESCRIPTION", "--");
    headerLine("TIME_STAMP", {});
    s += "DATA_INCLUDED\t3D\n";
    if (kept)
        for (const auto& [k, v] : kept->header) {
            static constexpr std::string_view written[] = { "NO_OF_CAMERAS", "NO_OF_ANALOG", "ANALOG_FREQUENCY",
                "DESCRIPTION", "TIME_STAMP", "TRAJECTORY_TYPES" };
            if (std::find(std::begin(written), std::end(written), k) == std::end(written) && !headerKey(k).empty())
                s += k + "\t" + v + "\n";
        }
    for (const auto& e : trial.events) {
        if (!std::isfinite(e.time))
            continue;
        std::string label = e.context.empty() ? e.label : e.context + " " + e.label;
        s += "EVENT\t" + escapeLabel(label.empty() ? std::string("Event") : label, kTab) + "\t";
        const double f = std::round(e.time * trial.frameRate) + 1.0;
        appendInteger(s, std::fabs(f) < 1e15 ? static_cast<std::int64_t>(f) : 0);
        s += '\t';
        appendShortest(s, e.time);
        s += '\n';
    }
    std::vector<std::string> labels(nm);
    s += "MARKER_NAMES";
    for (std::size_t m = 0; m < nm; ++m) {
        labels[m] = escapeLabel(trial.markers[m].label, kTab);
        if (labels[m].empty())
            labels[m] = unlabeledName(m);
        s += '\t';
        s += labels[m];
    }
    s += '\n';
    // TRAJECTORY_TYPES (Measured, Mixed, ...) names one type per marker: given back while the markers are those read.
    if (const std::string* types = keptValue("TRAJECTORY_TYPES"); types && countFields(*types, kTab) == nm)
        s += "TRAJECTORY_TYPES\t" + *types + "\n";
    s += "Frame\tTime";
    for (std::size_t m = 0; m < nm; ++m)
        s += "\t" + labels[m] + " X\t" + labels[m] + " Y\t" + labels[m] + " Z";
    s += '\n';

    const bool zeros = options.missing == MissingStyle::Zero;
    const std::vector<double>* times = keptTimes(trial);
    std::size_t originSamples = 0;
    Status rows = writeRows(s, frames, options, [&](std::size_t i) {
        appendInteger(s, trial.firstFrame + static_cast<std::int64_t>(i));
        s += '\t';
        appendShortest(s,
            times ? (*times)[i]
                  : static_cast<double>(trial.firstFrame - 1 + static_cast<std::int64_t>(i)) / trial.frameRate);
        for (std::size_t m = 0; m < nm; ++m) {
            const Trajectory& t = trial.markers[m].traj;
            if (writableSample(t, i)) {
                if (t.x[i] == 0.0 && t.y[i] == 0.0 && t.z[i] == 0.0)
                    ++originSamples;
                s += '\t';
                appendMm(s, t.x[i], scale, options.precision);
                s += '\t';
                appendMm(s, t.y[i], scale, options.precision);
                s += '\t';
                appendMm(s, t.z[i], scale, options.precision);
            } else {
                s += zeros ? "\t0\t0\t0" : "\t\t\t";
            }
        }
    });
    if (!rows.ok())
        return rows;
    if (originSamples && options.warnings)
        options.warnings->push_back("QTM TSV: " + std::to_string(originSamples)
            + " samples at exactly 0 0 0 will read back as missing (QTM's mark of a marker not seen)");
    appendBytes(out, s);
    return Ok {};
}

} // namespace

std::unique_ptr<TrialFormat> makeQtmTsvFormat()
{
    return std::make_unique<QtmTsvFormat>();
}

} // namespace trajfill
