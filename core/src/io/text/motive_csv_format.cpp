// SPDX-License-Identifier: GPL-3.0-or-later
// OptiTrack Motive CSV export, Format Version 1.2x (read only; docs/text-formats.md, "OptiTrack Motive CSV").
// Layout: line 1 "Format Version,1.23,Take Name,...,Capture Frame Rate,120,Export Frame Rate,120,...,
// Length Units,Millimeters,..." (key, value pairs), an empty line, then rows whose first cell is empty:
// ",Type,..." (Marker, Rigid Body, Rigid Body Marker, Bone, Bone Marker), ",Name,...", ",ID,...",
// ",Parent,..." (newer versions), ",,Position,Position,Rotation,..." then "Frame,Time (Seconds),X,Y,Z,W,..."
// and one row per frame. Marker, Rigid Body Marker and Bone Marker positions are read as points;
// rigid-body and bone poses (rotation, position, mean marker error) and marker quality are skipped.
// Missing samples are empty cells.
#include "io/formats_private.h"
#include "io/text/text_common.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace trajfill {

namespace {

using namespace text;

constexpr std::string_view kComma = ",";

/// The cells of a CSV line as views into it, trimmed: fields between commas; a field in double quotes may hold
/// commas and is given without its quotes (a doubled quote inside stays doubled). Used for the header rows only
/// (data rows are numbers, read with a FieldCursor); 16 bytes a cell, whatever the cell.
void splitQuoted(std::string_view line, std::vector<std::string_view>& out)
{
    out.clear();
    std::size_t i = 0;
    for (;;) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t'))
            ++i;
        std::string_view cell;
        if (i < line.size() && line[i] == '"') {
            const std::size_t b = ++i;
            while (i < line.size() && !(line[i] == '"' && (i + 1 >= line.size() || line[i + 1] != '"')))
                i += (line[i] == '"') ? 2 : 1;
            cell = line.substr(b, std::min(i, line.size()) - b);
            i = std::min(i + 1, line.size());
            const std::size_t comma = line.find(',', i);
            i = comma == std::string_view::npos ? line.size() : comma;
        } else {
            const std::size_t comma = line.find(',', i);
            const std::size_t e = comma == std::string_view::npos ? line.size() : comma;
            cell = trim(line.substr(i, e - i));
            i = e;
        }
        out.push_back(cell);
        if (i >= line.size())
            return;
        ++i; // the comma
    }
}

bool isFormatVersionLine(std::string_view line)
{
    return startsWithNoCase(trim(line), "Format Version,");
}

/// The first cell of a line, trimmed.
std::string_view firstCell(std::string_view line)
{
    return trim(line.substr(0, line.find(',')));
}

/// Millimetres per unit of Motive's "Length Units"; 0 when unknown.
double mmPerUnit(std::string_view units)
{
    if (equalsNoCase(units, "Millimeters") || equalsNoCase(units, "Millimetres"))
        return 1.0;
    if (equalsNoCase(units, "Centimeters") || equalsNoCase(units, "Centimetres"))
        return 10.0;
    if (equalsNoCase(units, "Meters") || equalsNoCase(units, "Metres"))
        return 1000.0;
    if (equalsNoCase(units, "Inches"))
        return 25.4;
    return 0.0;
}

/// One point read from three columns (X, Y, Z of one asset's Position).
struct PointColumns
{
    std::size_t column; ///< of X; Y and Z follow
    std::size_t marker; ///< index in trial.markers
};

class MotiveCsvFormat final : public TextFormat
{
public:
    MotiveCsvFormat()
        : TextFormat({ "motive-csv", "OptiTrack Motive CSV", { "csv" }, "Motive CSV", false })
    {
    }

    int sniff(std::span<const std::byte> head) const override
    {
        LineReader lr(head);
        const auto first = lr.next();
        if (!first || !isFormatVersionLine(*first))
            return 0;
        // "Format Version,1.23,Take Name,..." (any version: an older or newer one is refused by the reader).
        return 95;
    }

private:
    void parse(std::span<const std::byte> bytes, const ReadOptions& options, Trial& trial,
        std::vector<std::string>& warnings) const override;
};

void MotiveCsvFormat::parse(std::span<const std::byte> bytes, const ReadOptions& options, Trial& trial,
    std::vector<std::string>& warnings) const
{
    LineReader lr(bytes);
    Progress progress(options, bytes.size());
    const char* layout = "a Motive CSV export has the Format Version line, the Type, Name and ID rows (and Parent), "
                         "the Position/Rotation row, then the Frame,Time (Seconds),X,Y,Z... line";

    const auto line1 = lr.next();
    if (!line1 || (isBlank(*line1) && lr.atEnd()))
        fail(ErrorCode::Truncated, 0, "the file is empty; a Motive CSV export starts with a Format Version line");
    if (!isFormatVersionLine(*line1))
        fail(ErrorCode::Malformed, 1, "not a Motive CSV export: the first line does not start with 'Format Version,'");

    // Line 1: key, value pairs.
    std::vector<std::string_view> cells;
    splitQuoted(*line1, cells);
    auto setting = [&](std::string_view key) -> std::optional<std::string_view> {
        for (std::size_t i = 0; i + 1 < cells.size(); i += 2)
            if (equalsNoCase(cells[i], key))
                return cells[i + 1];
        return std::nullopt;
    };
    auto settingNumber = [&](std::string_view key) -> double {
        const auto v = setting(key);
        const auto d = v ? parseNumber(*v) : std::nullopt;
        return d && std::isfinite(*d) && *d > 0 ? *d : 0.0;
    };
    const std::string version(setting("Format Version").value_or(""));
    const auto versionNumber = parseNumber(version);
    if (!versionNumber || *versionNumber < 1.0 || *versionNumber >= 2.0)
        fail(ErrorCode::Unsupported, 1,
            "Motive CSV Format Version '" + excerpt(version) + "' is not one TrajFill reads (1.x, e.g. 1.23)");
    const double exportRate = settingNumber("Export Frame Rate");
    const double captureRate = settingNumber("Capture Frame Rate");
    double scale = 1.0;
    if (const auto u = setting("Length Units")) {
        scale = mmPerUnit(*u);
        if (scale == 0.0)
            fail(ErrorCode::Unsupported, 1,
                "Length Units '" + excerpt(*u)
                    + "' is not one TrajFill knows (Meters, "
                      "Centimeters, Millimeters, Inches)");
    } else {
        scale = 1000.0;
        warnings.emplace_back("Motive CSV: line 1 has no Length Units; the positions are taken as meters, Motive's own "
                              "unit, and scaled to mm");
    }
    const std::string units(setting("Length Units").value_or("Meters"));
    const std::string takeName(setting("Take Name").value_or(""));

    // The header rows up to "Frame,Time (Seconds),...": their second cell says what they are.
    std::vector<std::string_view> types, names, parents, kinds, axes;
    std::int64_t axesLine = 0;
    while (auto l = lr.next()) {
        if (isBlank(*l))
            continue;
        if (equalsNoCase(firstCell(*l), "Frame")) {
            splitQuoted(withoutBlankTail(*l, kComma), axes);
            axesLine = lr.lineNumber();
            break;
        }
        splitQuoted(*l, cells);
        if (!cells.front().empty() || cells.size() < 2)
            fail(ErrorCode::Malformed, lr.lineNumber(),
                "expected a header row (',Type,...', ',Name,...', ',ID,...', ',Parent,...' or the Position row), found "
                "'" + excerpt(*l)
                    + "'; " + layout);
        const std::string_view what = cells[1];
        auto keep = [&](std::vector<std::string_view>& into) {
            into.assign(
                cells.begin() + std::min<std::ptrdiff_t>(2, static_cast<std::ptrdiff_t>(cells.size())), cells.end());
        };
        if (equalsNoCase(what, "Type"))
            keep(types);
        else if (equalsNoCase(what, "Name"))
            keep(names);
        else if (equalsNoCase(what, "Parent"))
            keep(parents);
        else if (what.empty())
            keep(kinds);
        else if (!equalsNoCase(what, "ID"))
            warnings.push_back("Motive CSV line " + std::to_string(lr.lineNumber()) + ": header row '" + excerpt(what)
                + "' is not known; skipped");
    }
    if (axesLine == 0)
        fail(ErrorCode::Truncated, lr.lineNumber(),
            std::string("the file ends before the Frame,Time (Seconds),X,Y,Z... line; ") + layout);
    if (axes.size() < 2 || !equalsNoCase(axes[0], "Frame") || !startsWithNoCase(axes[1], "Time"))
        fail(ErrorCode::Malformed, axesLine, "expected 'Frame,Time (Seconds),X,Y,Z,...'");
    // The axis of a last column may be empty (Mean Marker Error, Marker Quality): the Type row counts too.
    const std::size_t columns = std::max(axes.size(), types.size() + 2);
    const std::size_t dataCols = columns - 2;
    types.resize(dataCols);
    axes.resize(columns);
    names.resize(std::max(names.size(), dataCols));
    kinds.resize(std::max(kinds.size(), dataCols));
    parents.resize(std::max(parents.size(), dataCols));

    // Points: X, Y, Z of a Marker's, Rigid Body Marker's or Bone Marker's Position.
    const std::size_t budget = sampleBudget(bytes.size());
    std::vector<PointColumns> points;
    std::vector<std::string> labels; // as the file names them; made unique below
    std::vector<std::string_view> pointTypes;
    std::size_t skippedAssets = 0, skippedColumns = 0, rotationColumns = 0;
    std::string lastSkipped;
    for (std::size_t c = 0; c < dataCols;) {
        const std::string_view type = types[c];
        const bool pointType = equalsNoCase(type, "Marker") || equalsNoCase(type, "Rigid Body Marker")
            || equalsNoCase(type, "Bone Marker");
        if (pointType && equalsNoCase(kinds[c], "Position") && c + 2 < dataCols && equalsNoCase(axes[c + 2], "X")
            && equalsNoCase(axes[c + 3], "Y") && equalsNoCase(axes[c + 4], "Z") && types[c + 1] == type
            && types[c + 2] == type && names[c + 1] == names[c] && names[c + 2] == names[c]) {
            std::string label(names[c]);
            if (label.empty())
                label = unlabeledName(points.size());
            else if (!equalsNoCase(type, "Marker") && label.find(':') == std::string::npos && !parents[c].empty())
                label = std::string(parents[c]) + ":" + label;
            points.push_back({ c + 2, points.size() });
            labels.push_back(std::move(label));
            pointTypes.push_back(type);
            c += 3;
            continue;
        }
        if (equalsNoCase(kinds[c], "Rotation"))
            ++rotationColumns;
        if (!names[c].empty() && std::string(names[c]) + "\n" + std::string(type) != lastSkipped) {
            ++skippedAssets;
            lastSkipped = std::string(names[c]) + "\n" + std::string(type);
        }
        ++skippedColumns;
        ++c;
    }
    // Unique names: measured markers (type Marker) first, so that they keep the file's names; a rigid-body or bone
    // marker (Motive's solved position, often named like the measured one) whose name is taken gets its type appended.
    {
        std::set<std::string> used;
        std::vector<std::string> unique(labels.size());
        for (const bool measured : { true, false })
            for (std::size_t k = 0; k < labels.size(); ++k) {
                if (equalsNoCase(pointTypes[k], "Marker") != measured)
                    continue;
                std::string label = labels[k];
                for (int copy = 1; used.count(label); ++copy)
                    label = labels[k] + " [" + std::string(pointTypes[k])
                        + (copy > 1 ? " " + std::to_string(copy) : std::string()) + "]";
                used.insert(label);
                unique[k] = std::move(label);
            }
        trial.markers.reserve(unique.size());
        for (auto& label : unique)
            addMarker(trial.markers, std::move(label));
    }
    const std::size_t n = trial.markers.size();
    if (n == 0) {
        if (dataCols == 0)
            fail(ErrorCode::Unsupported, axesLine,
                "this Motive export holds no marker positions (no columns besides Frame and Time); export it with "
                "Markers (or Rigid Body Markers) enabled");
        fail(ErrorCode::Unsupported, axesLine,
            "this Motive export holds no marker positions, only " + std::to_string(skippedColumns)
                + " columns of rigid-body or bone poses (" + std::to_string(rotationColumns)
                + " of them rotations); TrajFill reads Marker and Rigid Body Marker positions: export them with "
                  "Markers enabled");
    }
    if (skippedColumns)
        warnings.push_back("Motive CSV: " + std::to_string(skippedColumns) + " columns of "
            + std::to_string(skippedAssets)
            + " rigid bodies, bones or marker qualities skipped (their rotations, positions and errors); "
            + std::to_string(n) + " marker positions read");

    {
        const std::size_t rowsAhead = std::min(lr.linesAhead(), budget / std::max<std::size_t>(1, n));
        for (auto& m : trial.markers)
            reserveRows(m.traj, rowsAhead);
    }

    std::size_t rows = 0;
    std::int64_t firstFrame = 0, lastFrame = 0;
    double firstTime = 0.0, lastTime = 0.0;
    bool jumpWarned = false;
    while (auto l = lr.next()) {
        const std::int64_t ln = lr.lineNumber();
        progress.update(lr.position(), ln);
        if (isBlank(*l))
            continue;
        checkRowBudget(n, rows, budget, ln, "markers");
        const std::string_view usedCells = withoutBlankTail(*l, kComma);
        const std::size_t count = countFields(usedCells, kComma);
        if (count > columns)
            fail(ErrorCode::Malformed, ln,
                "this row has " + std::to_string(count) + " cells; the Frame,Time line (line "
                    + std::to_string(axesLine) + ") has " + std::to_string(columns));
        FieldCursor cur(usedCells, kComma);
        const std::string_view frameCell = cur.next().value_or("");
        const auto frame = parseInteger(frameCell);
        if (!frame)
            fail(ErrorCode::Malformed, ln,
                "expected a frame number in the first cell, found '" + excerpt(frameCell) + "'");
        const auto time = parseNumber(cur.next().value_or(""));
        // Only the point columns are parsed; the others are stepped over.
        std::size_t c = 2;
        for (const auto& p : points) {
            cur.skip(p.column - c);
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
                    failNotNumber(ln, "cell", p.column + a, *f);
                v[a] = *num * scale;
            }
            c = p.column + 3;
            appendSample(trial.markers[p.marker].traj, v, ok);
        }
        if (rows == 0) {
            firstFrame = *frame;
            firstTime = time.value_or(0.0);
        } else if (*frame != lastFrame + 1 && !jumpWarned) {
            warnings.push_back("Motive CSV: frame numbers are not consecutive at line " + std::to_string(ln) + " ("
                + std::to_string(lastFrame) + " then " + std::to_string(*frame) + "); rows are read in file order");
            jumpWarned = true;
        }
        lastFrame = *frame;
        lastTime = time.value_or(lastTime);
        ++rows;
    }
    if (rows == 0)
        warnings.emplace_back("Motive CSV: the export has no data rows");

    double rate = exportRate > 0 ? exportRate : captureRate;
    if (rate <= 0) {
        rate = rateFromTimes(firstTime, lastTime, rows);
        if (rate > 0)
            warnings.push_back("Motive CSV: line 1 has no Export or Capture Frame Rate; " + formatRate(rate)
                + " Hz taken from the Time column");
        else {
            rate = kDefaultRate;
            warnings.push_back(
                "Motive CSV: line 1 has no Export or Capture Frame Rate; assuming " + formatRate(rate) + " Hz");
        }
    }
    trial.frameRate = rate;
    trial.firstFrame = firstFrame;
    trial.units = "mm";
    trial.setFrameCountHint(rows);
    trial.source.format = "motive-csv";
    std::string detail = "Format Version " + version + ", " + units;
    if (scale != 1.0)
        detail += " (scaled to mm)";
    if (!takeName.empty())
        detail += ", take " + takeName;
    trial.source.detail = detail;
}

} // namespace

std::unique_ptr<TrialFormat> makeMotiveCsvFormat()
{
    return std::make_unique<MotiveCsvFormat>();
}

} // namespace trajfill
