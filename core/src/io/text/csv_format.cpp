// SPDX-License-Identifier: GPL-3.0-or-later
// Plain delimited numeric files: one row per frame, three columns (x, y, z) per marker, missing
// samples as NaN or empty cells. Separator: comma, semicolon, tab or spaces. An optional header
// line names the columns (LABEL_X, LABEL_Y, LABEL_Z ...; a leading Frame and/or Time column is used
// for the first frame and the frame rate). Without a header, markers are named M1..Mn and the rate
// is unknown (100 Hz assumed, with a warning). The writer produces Frame,Time,LABEL_X,LABEL_Y,LABEL_Z.
#include "io/formats_private.h"
#include "io/text/text_common.h"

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
};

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
        else if (L.timeCol < 0 && startsWithNoCase(t, "time"))
            L.timeCol = static_cast<int>(c);
        else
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
        bool first = true, pattern = false;
        std::size_t width = 0;
        char sep = 1;
        while (auto l = lr.next()) {
            // The last line of a cut head may be partial: do not judge it.
            if (lr.atEnd() && head.size() >= 4096)
                break;
            if (isBlank(*l))
                continue;
            if (sep == 1)
                sep = detectSeparator(*l);
            splitCells(*l, sep, cells);
            if (first) {
                first = false;
                if (!allNumeric(cells)) {
                    const Layout L = headerLayout(cells);
                    const std::size_t nc = cells.size() - L.firstCoord;
                    pattern = nc >= 3 && nc % 3 == 0 && axisStem(cells[L.firstCoord], 'X')
                        && axisStem(cells[L.firstCoord + 1], 'Y') && axisStem(cells[L.firstCoord + 2], 'Z');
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
        if (dataLines == 0)
            return 0;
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
    splitCells(*line, sep, cells);
    const std::int64_t firstLineNo = lr.lineNumber();

    Layout L;
    std::size_t columns = 0;
    bool pendingFirstRow = false;
    if (!allNumeric(cells)) {
        L = headerLayout(cells);
        const std::size_t used = usedCells(cells, L.firstCoord);
        const std::size_t nc = used - L.firstCoord;
        if (nc == 0 || nc % 3 != 0)
            fail(ErrorCode::Malformed, firstLineNo,
                "the header names " + std::to_string(nc) + " coordinate columns; a marker needs three (x, y, z)");
        for (std::size_t k = 0; k < nc / 3; ++k) {
            const std::size_t c = L.firstCoord + 3 * k;
            const auto sx = axisStem(cells[c], 'X');
            std::string nm;
            // The X column's stem names the marker (whether or not Y and Z agree), else the cell itself.
            if (sx)
                nm = std::string(*sx);
            else
                nm = std::string(trim(cells[c]));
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
    for (const auto& nm : L.names)
        addMarker(trial.markers, nm);

    std::size_t rows = 0;
    std::optional<std::int64_t> firstFrame;
    double firstTime = 0, lastTime = 0;
    bool timeOk = L.timeCol >= 0;
    auto addRow = [&](std::int64_t ln) {
        const std::size_t used = usedCells(cells, columns);
        if (used > columns)
            fail(ErrorCode::Malformed, ln,
                "this row has " + std::to_string(used) + " columns; the first row has " + std::to_string(columns));
        checkRowBudget(n, rows, budget, ln, "markers");
        for (std::size_t c = 0; c < used; ++c)
            if (!isNumericCell(cells[c]))
                failNotNumber(ln, "column", c, cells[c]);
        if (L.frameCol >= 0 && rows == 0 && static_cast<std::size_t>(L.frameCol) < used) {
            const auto f = parseInteger(cells[static_cast<std::size_t>(L.frameCol)]);
            if (f)
                firstFrame = *f;
        }
        if (L.timeCol >= 0) {
            const auto t = static_cast<std::size_t>(L.timeCol) < used
                ? parseNumber(cells[static_cast<std::size_t>(L.timeCol)])
                : std::nullopt;
            if (!t || !std::isfinite(*t))
                timeOk = false;
            else {
                if (rows == 0)
                    firstTime = *t;
                lastTime = *t;
            }
        }
        // Every cell was checked above; the cells past `used` are blank, so missing.
        for (std::size_t k = 0; k < n; ++k) {
            double v[3] = { 0, 0, 0 };
            const bool ok = readPoint(cells, L.firstCoord + 3 * k, ln, "column", false, v);
            appendSample(trial.markers[k].traj, v, ok);
        }
        ++rows;
    };
    if (pendingFirstRow)
        addRow(firstLineNo);
    while ((line = lr.next())) {
        const std::int64_t ln = lr.lineNumber();
        progress.update(lr.position(), ln);
        if (isBlank(*line))
            continue;
        splitCells(*line, sep, cells);
        addRow(ln);
    }

    const double timeRate = timeOk ? rateFromTimes(firstTime, lastTime, rows) : 0.0;
    if (timeRate > 0) {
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
    const std::size_t frames = trial.frameCount();
    const std::size_t nm = trial.markers.size();
    std::string s;
    s.reserve(1024 + frames * (16 + nm * 30));
    s += "Frame" + S + "Time";
    for (std::size_t m = 0; m < nm; ++m) {
        std::string label;
        for (char c : trial.markers[m].label)
            label.push_back(c == S[0] || c == '\n' || c == '\r' ? '_' : c);
        if (trim(label).empty())
            label = "M" + std::to_string(m + 1);
        s += S + label + "_X" + S + label + "_Y" + S + label + "_Z";
    }
    s += '\n';
    const char* missing = options.missing == MissingStyle::Zero ? "NaN" : "";
    Status rows = writeRows(s, frames, options, [&](std::size_t i) {
        const std::int64_t frame = trial.firstFrame + static_cast<std::int64_t>(i);
        appendInteger(s, frame);
        s += S;
        appendShortest(s, static_cast<double>(frame - 1) / rate);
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
