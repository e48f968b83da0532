// SPDX-License-Identifier: GPL-3.0-or-later
// Plain delimited numeric files: one row per frame, three columns (x, y, z) per marker, missing
// samples as NaN or empty cells. Separator: comma, semicolon, tab or spaces. An optional header
// line names the columns (LABEL_X, LABEL_Y, LABEL_Z ...; a leading Frame and/or Time column is used
// for the first frame and the frame rate). Without a header, markers are named M1..Mn and the rate
// is unknown (100 Hz assumed, with a warning). The writer produces Frame,Time,LABEL_X,LABEL_Y,LABEL_Z.
#include "io/formats_private.h"
#include "io/text/text_common.h"

#include <algorithm>
#include <cmath>

namespace trajfill {

namespace {

using namespace text;

/// The separator of a delimited line: ',', ';', tab, or 0 for runs of spaces.
char detectSeparator(std::string_view line)
{
    for (char c : { ',', ';', '\t' })
        if (line.find(c) != std::string_view::npos)
            return c;
    return 0;
}

void splitCells(std::string_view line, char sep, std::vector<std::string_view>& cells)
{
    if (sep == 0)
        splitWhitespace(line, cells);
    else
        splitOn(line, std::string_view(&sep, 1), cells);
}

bool isNumericCell(std::string_view c)
{
    return isMissingCell(c) || parseNumber(c).has_value();
}

bool allNumeric(const std::vector<std::string_view>& cells)
{
    for (const auto& c : cells)
        if (!isNumericCell(c))
            return false;
    return true;
}

/// "LASI_X" -> "LASI" when the cell ends in the given axis letter after a separator.
std::optional<std::string_view> axisStem(std::string_view cell, char axis)
{
    cell = trim(cell);
    if (cell.size() < 2)
        return std::nullopt;
    const char last = cell.back();
    if (last != axis && last != axis - 'A' + 'a')
        return std::nullopt;
    std::string_view stem = cell.substr(0, cell.size() - 1);
    if (!stem.empty()
        && (stem.back() == '_' || stem.back() == '.' || stem.back() == ':' || stem.back() == ' ' || stem.back() == '-'))
        stem.remove_suffix(1);
    else
        return std::nullopt;
    return trim(stem);
}

struct Layout
{
    bool header = false;
    int frameCol = -1;
    int timeCol = -1;
    std::size_t firstCoord = 0;
    std::vector<std::string> names;
    double headerRate = 0.0; ///< from a Time header "Time (50 Hz)"; 0 when it has none
};

/// The rate in a Time header such as "Time (50 Hz)" (written for trials of fewer than 2 frames,
/// whose Time column cannot tell it); 0 when there is none.
double rateInTimeHeader(std::string_view cell)
{
    const auto open = cell.find('(');
    const auto close = cell.rfind("Hz)");
    if (open == std::string_view::npos || close == std::string_view::npos || close <= open)
        return 0.0;
    const auto r = parseNumber(cell.substr(open + 1, close - open - 1));
    return r && std::isfinite(*r) && *r > 0 ? *r : 0.0;
}

Layout headerLayout(const std::vector<std::string_view>& cells)
{
    Layout L;
    L.header = true;
    std::size_t c = 0;
    for (; c < cells.size() && c < 2; ++c) {
        const auto t = trim(cells[c]);
        if (L.frameCol < 0
            && (equalsNoCase(t, "frame") || equalsNoCase(t, "frame#") || equalsNoCase(t, "frames")
                || equalsNoCase(t, "frame number") || equalsNoCase(t, "field #")))
            L.frameCol = static_cast<int>(c);
        else if (L.timeCol < 0 && startsWithNoCase(t, "time")) {
            L.timeCol = static_cast<int>(c);
            L.headerRate = rateInTimeHeader(t);
        } else
            break;
    }
    L.firstCoord = c;
    return L;
}

class CsvFormat final : public TextFormat
{
public:
    CsvFormat()
        : TextFormat({ "csv", "Numeric CSV (x, y, z columns)", { "csv", "txt" }, "CSV", true })
    {
    }

    int sniff(std::span<const std::byte> head) const override
    {
        LineReader lr(head);
        std::vector<std::string_view> cells;
        int dataLines = 0;
        bool first = true, pattern = false, indexOnly = false;
        std::size_t width = 0;
        char sep = 1;
        // The head is cut at a line end (FormatRegistry::detect); one cut elsewhere (at its size
        // bound) may end in a partial line: do not judge that one.
        const bool cutInLine =
            head.size() >= 4096 && static_cast<char>(head.back()) != '\n' && static_cast<char>(head.back()) != '\r';
        while (auto l = lr.next()) {
            if (lr.atEnd() && cutInLine)
                break;
            if (isBlank(*l))
                continue;
            if (sep == 1)
                sep = detectSeparator(*l);
            splitCells(withoutBlankTail(*l, sep == 0 ? std::string_view() : std::string_view(&sep, 1)), sep, cells);
            if (first) {
                first = false;
                if (!allNumeric(cells)) {
                    const Layout L = headerLayout(cells);
                    const std::size_t nc = cells.size() - L.firstCoord;
                    pattern = nc >= 3 && nc % 3 == 0 && axisStem(cells[L.firstCoord], 'X')
                        && axisStem(cells[L.firstCoord + 1], 'Y') && axisStem(cells[L.firstCoord + 2], 'Z');
                    // "Frame,Time" alone: what the writer writes for a trial of no markers.
                    indexOnly = L.firstCoord == 2 && nc == 0;
                    width = cells.size();
                    continue;
                }
            }
            if (!allNumeric(cells))
                return 0;
            if (width == 0)
                width = cells.size();
            if (++dataLines >= 20)
                break;
        }
        if (dataLines == 0) // a header alone (a trial of no frames) only when it is one the writer writes
            return pattern || indexOnly ? 40 : 0;
        if (pattern)
            return 60;
        return width % 3 == 0 ? 50 : 10;
    }

    Status write(const Trial& trial, std::vector<std::byte>& out, const WriteOptions& options) const override;

private:
    void parse(std::span<const std::byte> bytes, const ReadOptions& options, Trial& trial,
        std::vector<std::string>& warnings) const override;
};

void CsvFormat::parse(std::span<const std::byte> bytes, const ReadOptions& options, Trial& trial,
    std::vector<std::string>& warnings) const
{
    LineReader lr(bytes);
    Progress progress(options, bytes.size());
    std::vector<std::string_view> cells;

    std::optional<std::string_view> line;
    while ((line = lr.next()) && isBlank(*line)) { }
    if (!line)
        fail(ErrorCode::Truncated, 0, "the file is empty");
    const char sep = detectSeparator(*line);
    const std::string_view sepText = sep == 0 ? std::string_view() : std::string_view(&sep, 1);
    // The first line without its blank cells at the end (a header of millions of empty cells
    // costs nothing).
    splitCells(withoutBlankTail(*line, sepText), sep, cells);
    const std::int64_t firstLineNo = lr.lineNumber();

    Layout L;
    std::size_t columns = 0;
    bool pendingFirstRow = false;
    if (!allNumeric(cells)) {
        L = headerLayout(cells);
        const std::size_t used = usedCells(cells, L.firstCoord);
        const std::size_t nc = used - L.firstCoord;
        // No coordinate columns at all is a trial of no markers, when Frame or Time columns say so.
        if ((nc == 0 && L.firstCoord == 0) || nc % 3 != 0)
            fail(ErrorCode::Malformed, firstLineNo,
                "the header names " + std::to_string(nc) + " coordinate columns; a marker needs three (x, y, z)");
        for (std::size_t k = 0; k < nc / 3; ++k) {
            const std::size_t c = L.firstCoord + 3 * k;
            const auto sx = axisStem(cells[c], 'X');
            std::string nm;
            // The X column's stem names the marker (whether or not Y and Z agree), else the cell itself.
            if (sx)
                nm = unescapeLabel(*sx);
            else
                nm = unescapeLabel(trim(cells[c]));
            if (nm.empty())
                nm = "M" + std::to_string(k + 1);
            L.names.push_back(std::move(nm));
        }
        columns = used;
    } else {
        std::size_t used = cells.size();
        // A separator at the end of the line gives one empty last cell; it is not a column.
        if (sep != 0 && used > 1 && trim(cells[used - 1]).empty())
            --used;
        if (used % 3 != 0)
            fail(ErrorCode::Malformed, firstLineNo,
                "the rows have " + std::to_string(used) + " columns, not a multiple of 3 (x, y, z per marker)");
        for (std::size_t k = 0; k < used / 3; ++k)
            L.names.push_back("M" + std::to_string(k + 1));
        columns = used;
        pendingFirstRow = true;
        warnings.push_back("CSV without a header line: markers named M1 to M" + std::to_string(used / 3));
    }
    const std::size_t n = L.names.size();
    const std::size_t budget = sampleBudget(bytes.size());
    if (n > budget)
        fail(ErrorCode::Malformed, firstLineNo, "too many columns for the size of the file");
    trial.markers.reserve(n);
    for (auto& nm : L.names)
        addMarker(trial.markers, std::move(nm));
    // Every trajectory is sized once for the rows the rest of the file can hold (its line ends).
    {
        const std::size_t rowsAhead = std::min(lr.linesAhead(), budget / std::max<std::size_t>(1, n));
        for (auto& m : trial.markers)
            reserveRows(m.traj, rowsAhead);
    }

    std::size_t rows = 0;
    std::optional<std::int64_t> firstFrame;
    double firstTime = 0, lastTime = 0;
    bool timeOk = L.timeCol >= 0;
    // One row, read field by field from the line (FieldCursor): never split into a list.
    auto addRow = [&](std::string_view row, std::int64_t ln) {
        const std::string_view usedPart = withoutBlankTail(row, sepText);
        const std::size_t used = usedPart.empty() ? 0 : countFields(usedPart, sepText);
        if (used > columns)
            fail(ErrorCode::Malformed, ln,
                "this row has " + std::to_string(used) + " columns; the first row has " + std::to_string(columns));
        checkRowBudget(n, rows, budget, ln, "markers");
        std::optional<double> time;
        {
            FieldCursor cur(usedPart, sepText);
            for (std::size_t c = 0; c < used; ++c) {
                const std::string_view cell = cur.next().value_or("");
                if (!isNumericCell(cell))
                    failNotNumber(ln, "column", c, cell);
                if (L.frameCol >= 0 && rows == 0 && c == static_cast<std::size_t>(L.frameCol))
                    if (const auto f = parseInteger(cell))
                        firstFrame = *f;
                if (L.timeCol >= 0 && c == static_cast<std::size_t>(L.timeCol))
                    time = parseNumber(cell);
            }
        }
        if (L.timeCol >= 0) {
            if (!time || !std::isfinite(*time))
                timeOk = false;
            else {
                if (rows == 0)
                    firstTime = *time;
                lastTime = *time;
            }
        }
        // Every cell was checked above; the cells past `used` are blank, so missing.
        FieldCursor cur(usedPart, sepText);
        cur.skip(L.firstCoord);
        for (std::size_t k = 0; k < n; ++k) {
            double v[3] = { 0, 0, 0 };
            bool ok = true;
            for (std::size_t a = 0; a < 3; ++a) {
                const auto f = cur.next();
                if (!f || isMissingCell(*f)) {
                    ok = false;
                    continue;
                }
                v[a] = parseNumber(*f).value_or(0.0);
            }
            appendSample(trial.markers[k].traj, v, ok);
        }
        ++rows;
    };
    if (pendingFirstRow)
        addRow(*line, firstLineNo);
    while ((line = lr.next())) {
        const std::int64_t ln = lr.lineNumber();
        progress.update(lr.position(), ln);
        if (isBlank(*line))
            continue;
        addRow(*line, ln);
    }

    const double timeRate = timeOk ? rateFromTimes(firstTime, lastTime, rows) : 0.0;
    if (L.headerRate > 0 && rows < 2) {
        trial.frameRate = L.headerRate;
    } else if (timeRate > 0) {
        trial.frameRate = timeRate;
    } else {
        trial.frameRate = kDefaultRate;
        warnings.push_back("CSV: the frame rate is not in the file; assuming " + formatRate(kDefaultRate) + " Hz");
    }
    if (firstFrame)
        trial.firstFrame = *firstFrame;
    else if (timeRate > 0 && std::fabs(firstTime * timeRate) < 1e15)
        trial.firstFrame = static_cast<std::int64_t>(std::llround(firstTime * timeRate)) + 1;
    if (rows == 0)
        warnings.emplace_back("CSV: no data rows");
    trial.setFrameCountHint(rows);
    trial.source.format = "csv";
    trial.source.detail = std::string(sep == ',' ? "comma"
                                  : sep == ';'   ? "semicolon"
                                  : sep == '\t'  ? "tab"
                                                 : "space")
        + "-separated" + (L.header ? ", with header" : ", no header");
}

Status CsvFormat::write(const Trial& trial, std::vector<std::byte>& out, const WriteOptions& options) const
{
    const std::string& S = options.separator;
    if (S != "," && S != ";" && S != "\t")
        return makeError(
            ErrorCode::InvalidArgument, "numeric CSV is written with ',', ';' or tab as separator, not '" + S + "'");
    const double rate = trial.frameRate;
    if (!(rate > 0) || !std::isfinite(rate))
        return makeError(ErrorCode::InvalidArgument, "the trial has no frame rate; the CSV Time column needs one");
    if (auto st = checkFrameNumbers(trial, "CSV"); !st)
        return st;
    const std::size_t frames = trial.frameCount();
    const std::size_t nm = trial.markers.size();
    std::string s;
    s.reserve(1024 + frames * (16 + nm * 30));
    s += "Frame" + S + "Time";
    if (frames < 2) { // the Time column cannot tell the rate: the header does
        s += " (";
        appendShortest(s, rate);
        s += " Hz)";
    }
    for (std::size_t m = 0; m < nm; ++m) {
        // Every separator the reader may detect is escaped, whichever this file uses.
        std::string label = escapeLabel(trial.markers[m].label, ",;\t");
        if (label.empty())
            label = "M" + std::to_string(m + 1);
        s += S + label + "_X" + S + label + "_Y" + S + label + "_Z";
    }
    s += '\n';
    const char* missing = options.missing == MissingStyle::Zero ? "NaN" : "";
    const std::vector<double>* times = keptTimes(trial);
    Status rows = writeRows(s, frames, options, [&](std::size_t i) {
        const std::int64_t frame = trial.firstFrame + static_cast<std::int64_t>(i);
        appendInteger(s, frame);
        s += S;
        appendShortest(s, times ? (*times)[i] : static_cast<double>(frame - 1) / rate);
        for (std::size_t m = 0; m < nm; ++m) {
            const Trajectory& t = trial.markers[m].traj;
            const bool ok = writableSample(t, i);
            for (int a = 0; a < 3; ++a) {
                s += S;
                if (ok)
                    appendCoordinateText(s, a == 0 ? t.x[i] : a == 1 ? t.y[i] : t.z[i], options.precision);
                else
                    s += missing;
            }
        }
    });
    if (!rows.ok())
        return rows;
    appendBytes(out, s);
    return Ok {};
}

} // namespace

std::unique_ptr<TrialFormat> makeCsvFormat()
{
    return std::make_unique<CsvFormat>();
}

} // namespace trajfill
