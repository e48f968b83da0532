// SPDX-License-Identifier: GPL-3.0-or-later
// Vicon Nexus CSV export, TRAJECTORIES section (read only). Nexus 1.x: metadata lines, TRAJECTORIES,
// "100,Hz", the names line (",LFHD,,,RFHD,,,"), "Field #,X,Y,Z,...", rows "frame,x,y,z,...".
// Nexus 2.x: "Trajectories", "100", names (",,Subject:LFHD,,,"), "Frame,Sub Frame,X,Y,Z,...", a units
// line (",,mm,mm,mm,..."), rows "frame,subframe,x,y,z,...". Missing samples are empty cells. Other
// sections (Devices, Joints, Model Outputs, Segments) are skipped with a warning.
#include "io/formats_private.h"
#include "io/text/text_common.h"

#include <cmath>
#include <new>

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

class NexusCsvFormat final : public TrialFormat
{
public:
    std::string id() const override { return "nexus-csv"; }
    std::string displayName() const override { return "Vicon Nexus CSV"; }
    std::vector<std::string> extensions() const override { return { "csv" }; }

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

    Result<ReadOutcome> read(std::span<const std::byte> bytes, const std::string& name,
                             const ReadOptions& options) const override
    {
        try {
            return parse(bytes, options);
        } catch (const ParseError& e) {
            return toError(e, name);
        } catch (const std::bad_alloc&) {
            return makeError(ErrorCode::Unsupported, name + ": not enough memory to hold this CSV file");
        }
    }

private:
    ReadOutcome parse(std::span<const std::byte> bytes, const ReadOptions& options) const;
};

ReadOutcome NexusCsvFormat::parse(std::span<const std::byte> bytes, const ReadOptions& options) const
{
    ReadOutcome outcome;
    Trial& trial = outcome.trial;
    auto& warnings = outcome.warnings;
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
    const char sepChar = (rateLine->find(',') == std::string_view::npos && rateLine->find('\t') != std::string_view::npos) ? '\t' : ',';
    const std::string_view sep(&sepChar, 1);
    splitOn(*rateLine, sep, cells);
    const auto rate = parseNumber(cells[0]);
    if (!rate || !std::isfinite(*rate) || *rate <= 0)
        fail(ErrorCode::Malformed, lr.lineNumber(), "expected the frame rate (e.g. 100,Hz) after TRAJECTORIES, found '"
                                                        + std::string(trim(*rateLine).substr(0, 40)) + "'");

    const auto namesLine = lr.next();
    if (!namesLine)
        fail(ErrorCode::Truncated, lr.lineNumber(), std::string("the file ends after the rate line; ") + layout);
    const std::int64_t namesLineNo = lr.lineNumber();
    const auto axesLine = lr.next();
    if (!axesLine)
        fail(ErrorCode::Truncated, lr.lineNumber(), std::string("the file ends after the names line; ") + layout);
    const std::int64_t axesLineNo = lr.lineNumber();

    // The axes line: "Field #" or "Frame" [, "Sub Frame"], then X,Y,Z per marker.
    splitOn(*axesLine, sep, cells);
    std::size_t offset = cells.size();
    for (std::size_t c = 0; c < cells.size(); ++c)
        if (equalsNoCase(trim(cells[c]), "X")) {
            offset = c;
            break;
        }
    if (offset == 0 || offset > 2 || offset >= cells.size())
        fail(ErrorCode::Malformed, axesLineNo, "expected 'Field #,X,Y,Z,...' or 'Frame,Sub Frame,X,Y,Z,...'");
    std::size_t used = cells.size();
    while (used > offset && trim(cells[used - 1]).empty())
        --used;
    if ((used - offset) % 3 != 0)
        fail(ErrorCode::Malformed, axesLineNo, "the X,Y,Z columns do not come in threes ("
                                                   + std::to_string(used - offset) + " coordinate columns)");
    static const char* axes[3] = { "X", "Y", "Z" };
    for (std::size_t c = offset; c < used; ++c)
        if (!equalsNoCase(trim(cells[c]), axes[(c - offset) % 3]))
            fail(ErrorCode::Malformed, axesLineNo, "column " + std::to_string(c + 1) + " should be " + axes[(c - offset) % 3]
                                                       + ", found '" + std::string(trim(cells[c]).substr(0, 40)) + "'");
    const std::size_t n = (used - offset) / 3;
    const std::size_t budget = sampleBudget(bytes.size());

    splitOn(*namesLine, sep, cells);
    std::size_t unnamed = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t c = offset + 3 * k;
        Marker m;
        m.label = c < cells.size() ? std::string(trim(cells[c])) : std::string();
        if (m.label.empty()) {
            m.label = "Unlabel#" + std::to_string(k + 1);
            ++unnamed;
        }
        trial.markers.push_back(std::move(m));
    }
    if (unnamed)
        warnings.push_back("Nexus CSV line " + std::to_string(namesLineNo) + ": " + std::to_string(unnamed)
                           + " trajectories have no name; named Unlabel#k");

    // Optional units line (Nexus 2.x).
    if (auto u = lr.peek(); u && !isBlank(*u)) {
        splitOn(*u, sep, cells);
        if (!parseNumber(cells[0])) {
            lr.next();
            if (offset < cells.size() && !trim(cells[offset]).empty())
                trial.units = std::string(trim(cells[offset]));
        }
    }

    std::size_t rows = 0;
    std::int64_t firstFrame = 1, lastFrame = 0;
    bool jumpWarned = false;
    while ((line = lr.next())) {
        const std::int64_t ln = lr.lineNumber();
        progress.update(lr.position(), ln);
        if (isBlank(*line))
            break;
        splitOn(*line, sep, cells);
        const auto frame = parseInteger(cells[0]);
        if (!frame) {
            if (!otherSection(*line).empty())
                break;
            fail(ErrorCode::Malformed, ln, "expected a frame number in the first cell, found '"
                                               + std::string(trim(cells[0]).substr(0, 40)) + "'");
        }
        if (n > budget / (rows + 1))
            fail(ErrorCode::Malformed, ln, "more frames and markers than the size of the file can hold");
        std::size_t usedCells = cells.size();
        while (usedCells > offset && trim(cells[usedCells - 1]).empty())
            --usedCells;
        if (usedCells > offset + 3 * n)
            fail(ErrorCode::Malformed, ln, "this row has " + std::to_string(usedCells) + " cells; the header has "
                                               + std::to_string(offset + 3 * n));
        for (std::size_t k = 0; k < n; ++k) {
            Trajectory& t = trial.markers[k].traj;
            double v[3] = { 0, 0, 0 };
            bool ok = true;
            for (std::size_t a = 0; a < 3; ++a) {
                const std::size_t c = offset + 3 * k + a;
                if (c >= cells.size() || isMissingCell(cells[c])) {
                    ok = false;
                    continue;
                }
                const auto num = parseNumber(cells[c]);
                if (!num)
                    fail(ErrorCode::Malformed, ln, "cell " + std::to_string(c + 1) + " ('"
                                                       + std::string(trim(cells[c]).substr(0, 40)) + "') is not a number");
                v[a] = *num;
            }
            if (ok && !(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2])))
                ok = false;
            t.x.push_back(ok ? v[0] : 0.0);
            t.y.push_back(ok ? v[1] : 0.0);
            t.z.push_back(ok ? v[2] : 0.0);
            t.valid.push_back(ok ? 1 : 0);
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
        warnings.push_back("Nexus CSV: the Trajectories section has no data rows");

    trial.frameRate = *rate;
    trial.firstFrame = firstFrame;
    trial.setFrameCountHint(rows);
    trial.source.format = "nexus-csv";
    trial.source.detail = offset == 2 ? "Nexus 2 layout (Frame, Sub Frame)" : "Nexus 1 layout (Field #)";
    return outcome;
}

} // namespace

std::unique_ptr<TrialFormat> makeNexusCsvFormat()
{
    return std::make_unique<NexusCsvFormat>();
}

} // namespace trajfill
