// SPDX-License-Identifier: GPL-3.0-or-later
// Helpers shared by the text readers and writers (TRC, Mokka text, Nexus CSV, numeric CSV):
// line iteration over a byte span, field splitting, locale-free number parsing and printing,
// errors that name the file and the line, and bounds on what a reader may allocate.
#pragma once

#include <trajfill/io/formats.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace trajfill::text {

/// Thrown inside a reader, caught by its read() and turned into an Error.
struct ParseError
{
    ErrorCode code = ErrorCode::Malformed;
    std::string message; ///< without the file name
    std::int64_t line = 0; ///< 1-based; 0 = not tied to a line
};

[[noreturn]] void fail(ErrorCode code, std::int64_t line, std::string message);

/// Turn a ParseError into an Error naming the file.
Error toError(const ParseError& e, const std::string& name);

/// What a text format says of itself.
struct TextFormatInfo
{
    const char* id;
    const char* displayName;
    std::vector<std::string> extensions;
    /// Names the file in the out-of-memory message: "not enough memory to hold this <kind> file".
    const char* kind;
    bool canWrite;
};

/// A text format: id, name, extensions and canWrite from its TextFormatInfo; read() runs parse()
/// and turns a ParseError, or running out of memory, into an Error naming the file.
class TextFormat : public TrialFormat
{
public:
    std::string id() const final { return m_info.id; }
    std::string displayName() const final { return m_info.displayName; }
    std::vector<std::string> extensions() const final { return m_info.extensions; }
    bool canWrite() const final { return m_info.canWrite; }
    Result<ReadOutcome> read(
        std::span<const std::byte> bytes, const std::string& name, const ReadOptions& options) const final;

protected:
    explicit TextFormat(TextFormatInfo info)
        : m_info(std::move(info))
    {
    }
    /// Fill the trial and the warnings, or throw ParseError.
    virtual void parse(std::span<const std::byte> bytes, const ReadOptions& options, Trial& trial,
        std::vector<std::string>& warnings) const = 0;

private:
    TextFormatInfo m_info;
};

/// Iterates the lines of a text held in memory. Accepts LF, CRLF and lone CR line ends and
/// skips a UTF-8 byte order mark. Lines are views without their line end.
class LineReader
{
public:
    explicit LineReader(std::span<const std::byte> bytes);

    /// The next line, or nullopt at the end of the text.
    std::optional<std::string_view> next();
    /// Look at the next line without consuming it.
    std::optional<std::string_view> peek();
    /// 1-based number of the line last returned by next() (0 before the first).
    std::int64_t lineNumber() const { return m_line; }
    std::size_t position() const { return m_pos; }
    std::size_t size() const { return m_text.size(); }
    bool atEnd() const { return m_pos >= m_text.size(); }
    /// An upper bound of the lines still to come: the line ends left (LF, or lone CR when there is
    /// no LF) plus one. Readers size their arrays once with it.
    std::size_t linesAhead() const;

private:
    std::string_view m_text;
    std::size_t m_pos = 0;
    std::int64_t m_line = 0;
};

/// Reserve `rows` samples in every coordinate and valid array of the trajectory (sized once, so
/// a long file does not regrow them).
void reserveRows(Trajectory& trajectory, std::size_t rows);

/// Calls ReadOptions::progress now and then; fails with Cancelled when it returns false.
class Progress
{
public:
    Progress(const ReadOptions& options, std::size_t total)
        : m_options(options)
        , m_total(total)
    {
    }
    void update(std::size_t position, std::int64_t line);

private:
    const ReadOptions& m_options;
    std::size_t m_total;
    std::size_t m_next = 0;
};

std::string_view trim(std::string_view s);
bool startsWithNoCase(std::string_view s, std::string_view prefix);
bool equalsNoCase(std::string_view a, std::string_view b);
bool isBlank(std::string_view s);

/// Split on a separator string (kept empty fields). A separator of one space splits on single spaces.
void splitOn(std::string_view line, std::string_view sep, std::vector<std::string_view>& out);
/// Split on runs of spaces and tabs (no empty fields).
void splitWhitespace(std::string_view line, std::vector<std::string_view>& out);

/// The fields of one line, one at a time, without storing them (a line of millions of separators
/// costs no memory). With a separator: the fields between separators (empty ones kept), as
/// splitOn; without (empty separator): runs of spaces and tabs, as splitWhitespace.
class FieldCursor
{
public:
    FieldCursor(std::string_view line, std::string_view sep)
        : m_line(line)
        , m_sep(sep)
    {
    }
    /// The next field, or nullopt after the last.
    std::optional<std::string_view> next();
    /// Skip up to n fields; returns how many were skipped.
    std::size_t skip(std::size_t n);

private:
    std::string_view m_line;
    std::string_view m_sep;
    std::size_t m_pos = 0;
    bool m_done = false;
};

/// The line without the blank fields at its end (those usedCells drops): trailing spaces, tabs and
/// separators. The fields of the result are the used ones.
std::string_view withoutBlankTail(std::string_view line, std::string_view sep);
/// The number of fields FieldCursor gives for this line.
std::size_t countFields(std::string_view line, std::string_view sep);

/// Parse a decimal number in C locale (leading '+', exponents, "nan"/"inf" accepted); surrounding
/// spaces are ignored. nullopt when the text is not a number.
std::optional<double> parseNumber(std::string_view s);
/// A number that is an integer, within +-2^53.
std::optional<std::int64_t> parseInteger(std::string_view s);
/// True for "", "nan" (any case, optionally signed).
bool isMissingCell(std::string_view s);

/// A cell as quoted in a message: trimmed, at most 40 characters.
std::string excerpt(std::string_view cell);
/// Fails with "<what> <index + 1> ('<cell>') is not a number" at this line.
[[noreturn]] void failNotNumber(std::int64_t line, std::string_view what, std::size_t index, std::string_view cell);
/// The number of cells once blank cells at the end are dropped, never fewer than `keep`.
std::size_t usedCells(const std::vector<std::string_view>& cells, std::size_t keep);
/// Fails ("more frames and <what> than the size of the file can hold") when one more row of
/// `perRow` samples after `rows` rows would exceed the budget.
void checkRowBudget(std::size_t perRow, std::size_t rows, std::size_t budget, std::int64_t line, std::string_view what);

/// Reads x, y, z from cells first .. first + 2 into v. False when one of them is absent or a
/// missing cell; fails, naming the cell "<what> N", when one is not a number. With stopAtMissing
/// the cells after a missing one are not looked at.
bool readPoint(const std::vector<std::string_view>& cells, std::size_t first, std::int64_t line, std::string_view what,
    bool stopAtMissing, double v[3]);
/// Appends one frame: the point when `ok` and finite, else a missing sample. Returns whether it is valid.
bool appendSample(Trajectory& t, const double v[3], bool ok);
/// Appends a marker with this label and no samples.
void addMarker(std::vector<Marker>& markers, std::string label);
/// "Unlabel#<index + 1>", the name of a marker a file does not name.
std::string unlabeledName(std::size_t index);

/// Writers: a label as one field of a text file (docs/text-formats.md, "Labels"). Backslash,
/// control characters (below 0x20 and 0x7F: line ends, tabs), the characters of `separator`, and
/// spaces at either end are written as escapes: \\ \n \r \t and \xHH (two hex digits); every other
/// byte, UTF-8 or not, as it is. unescapeLabel reads them back, so every label round-trips.
std::string escapeLabel(std::string_view label, std::string_view separator);
/// Readers: undo escapeLabel. A backslash not starting one of those escapes is kept as it is.
std::string unescapeLabel(std::string_view field);

/// The largest frame number a text file holds so that its readers read it back exactly (the Mokka
/// reader takes a First frame header up to 1e15; TRC and CSV frame numbers up to 2^53).
constexpr std::int64_t kMaxTextFrameNumber = 1'000'000'000'000'000;
/// Writers: an error naming the format when a frame number of the trial (first to last) is beyond
/// +-kMaxTextFrameNumber, so a trial is never written as a file that reads back otherwise.
Status checkFrameNumbers(const Trial& trial, std::string_view format);

/// The Time column a reader kept (Trial::text), while it still has one finite value per frame; else null.
const std::vector<double>* keptTimes(const Trial& trial);

/// Writers: true when frame i of the trajectory is present and finite.
bool writableSample(const Trajectory& t, std::size_t i);
/// Writers: asks WriteOptions::progress every 65536 frames; true when it says to stop.
bool writeCancelled(const WriteOptions& options, std::size_t frame, std::size_t frames);

/// Writers: row(i) appends frame i to s for each frame, each row then ended by a line end;
/// fails with Cancelled when WriteOptions::progress says to stop.
template <class Row>
Status writeRows(std::string& s, std::size_t frames, const WriteOptions& options, Row&& row)
{
    for (std::size_t i = 0; i < frames; ++i) {
        row(i);
        s += '\n';
        if (writeCancelled(options, i, frames))
            return makeError(ErrorCode::Cancelled, "writing was cancelled");
    }
    return Ok {};
}

/// Shortest text that reads back to exactly this double, in fixed notation (no exponent).
void appendFixedShortest(std::string& out, double v);
/// Shortest text that reads back to exactly this double (may use an exponent).
void appendShortest(std::string& out, double v);
/// C++ default stream format (printf %.<precision>g), C locale.
void appendGeneral(std::string& out, double v, int precision);
/// A coordinate at WriteOptions::precision: the shortest exact text for kExactPrecision, else
/// printf %.<precision>g (an exponent where %g uses one).
void appendCoordinateText(std::string& out, double v, int precision);
/// The value rounded to `precision` significant digits (1 to 17), as printf %.<precision>g reads back.
double roundToSignificant(double v, int precision);
void appendInteger(std::string& out, std::int64_t v);

/// Append a string's bytes to the output buffer.
void appendBytes(std::vector<std::byte>& out, std::string_view s);

/// The most samples (markers x frames) a reader will hold for a file of this many bytes.
/// Every stored sample costs at least a separator in any of our text formats, so a file
/// asking for many more than its size is damaged or hostile.
std::size_t sampleBudget(std::size_t fileBytes);

/// Resize every trajectory to this many frames (new samples missing).
void growMissing(std::vector<Marker>& markers, std::size_t frames);

/// Frame rate assumed when a file does not tell (documented in docs/text-formats.md).
constexpr double kDefaultRate = 100.0;

/// Frame rate from the first and last time of n equally spaced frames; 0 when it cannot tell.
/// Rounded to a whole number of Hz when within 0.1 % of one (times are often printed to few digits).
double rateFromTimes(double firstTime, double lastTime, std::size_t frames);
/// A rate for a message: "100", "59.94".
std::string formatRate(double rate);

/// Name of the file without its folder.
std::string baseName(const std::string& path);

} // namespace trajfill::text
