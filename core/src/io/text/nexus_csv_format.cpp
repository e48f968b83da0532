// SPDX-License-Identifier: GPL-3.0-or-later
// Vicon Nexus CSV export, TRAJECTORIES section (read only). Nexus 1.x: metadata lines, TRAJECTORIES,
// "100,Hz", the names line (",LFHD,,,RFHD,,,"), "Field #,X,Y,Z,...", rows "frame,x,y,z,...".
// Nexus 2.x: "Trajectories", "100", names (",,Subject:LFHD,,,"), "Frame,Sub Frame,X,Y,Z,...", a units
// line (",,mm,mm,mm,..."), rows "frame,subframe,x,y,z,...". Missing samples are empty cells. Other
// sections (Devices, Joints, Model Outputs, Segments) are skipped with a warning.
#include "io/formats_private.h"
#include "io/text/text_common.h"

#include <algorithm>
#include <cmath>

namespace trajfill {

namespace {

using namespace text;

bool isTrajectoriesLine(std::string_view line)
{
    const auto c = line.find_first_of(",\t");
    return equalsNoCase(trim(line.substr(0, c)), "trajectories");
}

/// A Nexus section title other than Trajectories, or empty.
std::string_view otherSection(std::string_view line)
{
    const auto c = line.find_first_of(",\t");
    const auto first = trim(line.substr(0, c));
    for (const char* s : { "Devices", "Joints", "Model Outputs", "Segments", "Events" })
        if (equalsNoCase(first, s))
            return first;
    return {};
}

class NexusCsvFormat final : public TextFormat
{
public:
    NexusCsvFormat()
        : TextFormat({ "nexus-csv", "Vicon Nexus CSV", { "csv" }, "CSV", false })
    {
    }

    int sniff(std::span<const std::byte> head) const override
    {
        LineReader lr(head);
        bool firstNonBlank = true;
        int lines = 0;
        while (auto l = lr.next()) {
            if (++lines > 200)
                break;
            if (isTrajectoriesLine(*l))
                return 90;
            if (isBlank(*l))
                continue;
            if (firstNonBlank && !otherSection(*l).empty())
                return 60;
            firstNonBlank = false;
        }
        return 0;
    }

private:
    void parse(std::span<const std::byte> bytes, const ReadOptions& options, Trial& trial,
        std::vector<std::string>& warnings) const override;
};

void NexusCsvFormat::parse(std::span<const std::byte> bytes, const ReadOptions& options, Trial& trial,
    std::vector<std::string>& warnings) const
{
    LineReader lr(bytes);
    Progress progress(options, bytes.size());
    std::vector<std::string_view> cells;

    std::optional<std::string_view> line;
    bool found = false;
    while ((line = lr.next())) {
        if (isTrajectoriesLine(*line)) {
            found = true;
            break;
        }
        if (const auto sec = otherSection(*line); !sec.empty())
            warnings.push_back("Nexus CSV: section '" + std::string(sec) + "' (line " + std::to_string(lr.lineNumber())
                + ") skipped; only Trajectories are read");
    }
    if (!found) {
        if (lr.lineNumber() == 0)
            fail(ErrorCode::Truncated, 0, "the file is empty");
        fail(ErrorCode::Malformed, 0, "no TRAJECTORIES section: this is not a Vicon Nexus trajectory export");
    }
    const std::int64_t sectionLine = lr.lineNumber();
    const char* layout = "after TRAJECTORIES come the rate line (100,Hz), the marker names and the "
                         "Field #/Frame,X,Y,Z line";

    const auto rateLine = lr.next();
    if (!rateLine)
        fail(ErrorCode::Truncated, sectionLine, std::string("the file ends after the TRAJECTORIES line; ") + layout);
    const char sepChar =
        (rateLine->find(',') == std::string_view::npos && rateLine->find('\t') != std::string_view::npos) ? '\t' : ',';
    const std::string_view sep(&sepChar, 1);
    const auto rate = parseNumber(FieldCursor(*rateLine, sep).next().value_or(""));
    if (!rate || !std::isfinite(*rate) || *rate <= 0)
        fail(ErrorCode::Malformed, lr.lineNumber(),
            "expected the frame rate (e.g. 100,Hz) after TRAJECTORIES, found '" + excerpt(*rateLine) + "'");

    const auto namesLine = lr.next();
    if (!namesLine)
        fail(ErrorCode::Truncated, lr.lineNumber(), std::string("the file ends after the rate line; ") + layout);
    const std::int64_t namesLineNo = lr.lineNumber();
    const auto axesLine = lr.next();
    if (!axesLine)
        fail(ErrorCode::Truncated, lr.lineNumber(), std::string("the file ends after the names line; ") + layout);
    const std::int64_t axesLineNo = lr.lineNumber();

    // The axes line: "Field #" or "Frame" [, "Sub Frame"], then X,Y,Z per marker.
    splitOn(withoutBlankTail(*axesLine, sep), sep, cells);
    std::size_t offset = cells.size();
    for (std::size_t c = 0; c < cells.size(); ++c)
        if (equalsNoCase(trim(cells[c]), "X")) {
            offset = c;
            break;
        }
    if (offset == 0 || offset > 2 || offset >= cells.size())
        fail(ErrorCode::Malformed, axesLineNo, "expected 'Field #,X,Y,Z,...' or 'Frame,Sub Frame,X,Y,Z,...'");
    const std::size_t used = usedCells(cells, offset);
    if ((used - offset) % 3 != 0)
        fail(ErrorCode::Malformed, axesLineNo,
            "the X,Y,Z columns do not come in threes (" + std::to_string(used - offset) + " coordinate columns)");
    static const char* axes[3] = { "X", "Y", "Z" };
    for (std::size_t c = offset; c < used; ++c)
        if (!equalsNoCase(trim(cells[c]), axes[(c - offset) % 3]))
            fail(ErrorCode::Malformed, axesLineNo,
                "column " + std::to_string(c + 1) + " should be " + axes[(c - offset) % 3] + ", found '"
                    + excerpt(cells[c]) + "'");
    const std::size_t n = (used - offset) / 3;
    const std::size_t budget = sampleBudget(bytes.size());

    trial.markers.reserve(n);
    std::size_t unnamed = 0;
    FieldCursor names(*namesLine, sep);
    names.skip(offset);
    for (std::size_t k = 0; k < n; ++k) {
        const auto f = names.next();
        names.skip(2);
        std::string label = f ? std::string(trim(*f)) : std::string();
        if (label.empty()) {
            label = unlabeledName(k);
            ++unnamed;
        }
        addMarker(trial.markers, std::move(label));
    }
    if (unnamed)
        warnings.push_back("Nexus CSV line " + std::to_string(namesLineNo) + ": " + std::to_string(unnamed)
            + " trajectories have no name; named Unlabel#k");

    // Optional units line (Nexus 2.x).
    if (auto u = lr.peek(); u && !isBlank(*u)) {
        FieldCursor c(*u, sep);
        if (!parseNumber(c.next().value_or(""))) {
            lr.next();
            c.skip(offset - 1);
            if (const auto unit = c.next(); unit && !trim(*unit).empty())
                trial.units = std::string(trim(*unit));
        }
    }

    // Every trajectory is sized once for the rows the rest of the file can hold (its line ends).
    {
        const std::size_t rowsAhead = std::min(lr.linesAhead(), budget / std::max<std::size_t>(1, n));
        for (auto& m : trial.markers)
            reserveRows(m.traj, rowsAhead);
    }

    std::size_t rows = 0;
    std::int64_t firstFrame = 1, lastFrame = 0;
    bool jumpWarned = false;
    while ((line = lr.next())) {
        const std::int64_t ln = lr.lineNumber();
        progress.update(lr.position(), ln);
        if (isBlank(*line))
            break;
        FieldCursor cur(*line, sep);
        const std::string_view frameCell = cur.next().value_or("");
        const auto frame = parseInteger(frameCell);
        if (!frame) {
            if (!otherSection(*line).empty())
                break;
            fail(ErrorCode::Malformed, ln,
                "expected a frame number in the first cell, found '" + excerpt(frameCell) + "'");
        }
        checkRowBudget(n, rows, budget, ln, "markers");
        const std::size_t rowCells = std::max(countFields(withoutBlankTail(*line, sep), sep), offset);
        if (rowCells > offset + 3 * n)
            fail(ErrorCode::Malformed, ln,
                "this row has " + std::to_string(rowCells) + " cells; the header has "
                    + std::to_string(offset + 3 * n));
        cur.skip(offset - 1);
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
                    failNotNumber(ln, "cell", offset + 3 * k + a, *f);
                v[a] = *num;
            }
            appendSample(trial.markers[k].traj, v, ok);
        }
        if (rows == 0)
            firstFrame = *frame;
        else if (*frame != lastFrame + 1 && !jumpWarned) {
            warnings.push_back("Nexus CSV: frame numbers are not consecutive at line " + std::to_string(ln)
                + "; rows are read in file order");
            jumpWarned = true;
        }
        lastFrame = *frame;
        ++rows;
    }
    while ((line = lr.next()))
        if (const auto sec = otherSection(*line); !sec.empty())
            warnings.push_back("Nexus CSV: section '" + std::string(sec) + "' (line " + std::to_string(lr.lineNumber())
                + ") skipped; only Trajectories are read");
    if (rows == 0)
        warnings.emplace_back("Nexus CSV: the Trajectories section has no data rows");

    trial.frameRate = *rate;
    trial.firstFrame = firstFrame;
    trial.setFrameCountHint(rows);
    trial.source.format = "nexus-csv";
    trial.source.detail = offset == 2 ? "Nexus 2 layout (Frame, Sub Frame)" : "Nexus 1 layout (Field #)";
}

} // namespace

std::unique_ptr<TrialFormat> makeNexusCsvFormat()
{
    return std::make_unique<NexusCsvFormat>();
}

} // namespace trajfill
