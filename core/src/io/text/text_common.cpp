// SPDX-License-Identifier: GPL-3.0-or-later
#include "io/text/text_common.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <new>

namespace trajfill::text {

void fail(ErrorCode code, std::int64_t line, std::string message)
{
    throw ParseError { code, std::move(message), line };
}

Error toError(const ParseError& e, const std::string& name)
{
    Error err;
    err.code = e.code;
    err.message = name + ": " + e.message;
    if (e.line > 0)
        err.line = e.line;
    return err;
}

Result<ReadOutcome> TextFormat::read(
    std::span<const std::byte> bytes, const std::string& name, const ReadOptions& options) const
{
    try {
        ReadOutcome outcome;
        parse(bytes, options, outcome.trial, outcome.warnings);
        return outcome;
    } catch (const ParseError& e) {
        return toError(e, name);
    } catch (const std::bad_alloc&) {
        return makeError(ErrorCode::Unsupported, name + ": not enough memory to hold this " + m_info.kind + " file");
    }
}

LineReader::LineReader(std::span<const std::byte> bytes)
    : m_text(reinterpret_cast<const char*>(bytes.data()), bytes.size())
{
    if (m_text.size() >= 3 && m_text.substr(0, 3) == "\xEF\xBB\xBF")
        m_pos = 3;
}

std::optional<std::string_view> LineReader::next()
{
    if (m_pos >= m_text.size())
        return std::nullopt;
    const char* begin = m_text.data() + m_pos;
    const std::size_t left = m_text.size() - m_pos;
    // One pass to the first CR or LF: LF, CRLF and lone CR (classic Mac) all end a line.
    std::size_t len = 0;
    while (len < left && begin[len] != '\n' && begin[len] != '\r')
        ++len;
    std::size_t advance = len;
    if (len < left) {
        advance = len + 1;
        if (begin[len] == '\r' && len + 1 < left && begin[len + 1] == '\n')
            advance = len + 2;
    }
    const std::string_view line(begin, len);
    m_pos += advance;
    ++m_line;
    return line;
}

std::optional<std::string_view> LineReader::peek()
{
    const std::size_t pos = m_pos;
    const std::int64_t line = m_line;
    auto l = next();
    m_pos = pos;
    m_line = line;
    return l;
}

std::size_t LineReader::linesAhead() const
{
    const std::string_view rest = m_text.substr(std::min(m_pos, m_text.size()));
    std::size_t ends = static_cast<std::size_t>(std::count(rest.begin(), rest.end(), '\n'));
    if (ends == 0)
        ends = static_cast<std::size_t>(std::count(rest.begin(), rest.end(), '\r'));
    return ends + 1;
}

void reserveRows(Trajectory& t, std::size_t rows)
{
    t.x.reserve(rows);
    t.y.reserve(rows);
    t.z.reserve(rows);
    t.valid.reserve(rows);
}

void Progress::update(std::size_t position, std::int64_t line)
{
    if (!m_options.progress || position < m_next)
        return;
    m_next = position + (1u << 20); // about once per MiB
    const double f = m_total ? static_cast<double>(position) / static_cast<double>(m_total) : 1.0;
    if (!m_options.progress(std::min(1.0, f)))
        fail(ErrorCode::Cancelled, line, "reading was cancelled");
}

std::string_view trim(std::string_view s)
{
    std::size_t b = 0, e = s.size();
    while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r' || s[b] == '\n'))
        ++b;
    while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r' || s[e - 1] == '\n'))
        --e;
    return s.substr(b, e - b);
}

static char lower(char c)
{
    return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
}

bool startsWithNoCase(std::string_view s, std::string_view prefix)
{
    if (s.size() < prefix.size())
        return false;
    for (std::size_t i = 0; i < prefix.size(); ++i)
        if (lower(s[i]) != lower(prefix[i]))
            return false;
    return true;
}

bool equalsNoCase(std::string_view a, std::string_view b)
{
    return a.size() == b.size() && startsWithNoCase(a, b);
}

bool isBlank(std::string_view s)
{
    return trim(s).empty();
}

void splitOn(std::string_view line, std::string_view sep, std::vector<std::string_view>& out)
{
    out.clear();
    if (sep.empty()) {
        out.push_back(line);
        return;
    }
    if (sep.size() == 1) {
        const char c = sep[0];
        std::size_t start = 0;
        for (;;) {
            const void* hit = std::memchr(line.data() + start, c, line.size() - start);
            if (!hit) {
                out.push_back(line.substr(start));
                return;
            }
            const auto p = static_cast<std::size_t>(static_cast<const char*>(hit) - line.data());
            out.push_back(line.substr(start, p - start));
            start = p + 1;
        }
    }
    std::size_t start = 0;
    for (;;) {
        const std::size_t p = line.find(sep, start);
        if (p == std::string_view::npos) {
            out.push_back(line.substr(start));
            return;
        }
        out.push_back(line.substr(start, p - start));
        start = p + sep.size();
    }
}

void splitWhitespace(std::string_view line, std::vector<std::string_view>& out)
{
    out.clear();
    std::size_t i = 0;
    const std::size_t n = line.size();
    while (i < n) {
        while (i < n && (line[i] == ' ' || line[i] == '\t'))
            ++i;
        if (i >= n)
            break;
        const std::size_t b = i;
        while (i < n && line[i] != ' ' && line[i] != '\t')
            ++i;
        out.push_back(line.substr(b, i - b));
    }
}

std::optional<std::string_view> FieldCursor::next()
{
    if (m_done)
        return std::nullopt;
    const std::size_t n = m_line.size();
    if (m_sep.empty()) {
        while (m_pos < n && (m_line[m_pos] == ' ' || m_line[m_pos] == '\t'))
            ++m_pos;
        if (m_pos >= n) {
            m_done = true;
            return std::nullopt;
        }
        const std::size_t b = m_pos;
        while (m_pos < n && m_line[m_pos] != ' ' && m_line[m_pos] != '\t')
            ++m_pos;
        return m_line.substr(b, m_pos - b);
    }
    const std::size_t p = m_sep.size() == 1 ? m_line.find(m_sep[0], m_pos) : m_line.find(m_sep, m_pos);
    const std::size_t b = m_pos;
    if (p == std::string_view::npos) {
        m_done = true;
        return m_line.substr(b);
    }
    m_pos = p + m_sep.size();
    return m_line.substr(b, p - b);
}

std::size_t FieldCursor::skip(std::size_t n)
{
    std::size_t k = 0;
    while (k < n && next())
        ++k;
    return k;
}

std::string_view withoutBlankTail(std::string_view line, std::string_view sep)
{
    for (;;) {
        std::size_t e = line.size();
        while (e > 0 && (line[e - 1] == ' ' || line[e - 1] == '\t' || line[e - 1] == '\r' || line[e - 1] == '\n'))
            --e;
        line = line.substr(0, e);
        if (!sep.empty() && line.size() >= sep.size() && line.substr(line.size() - sep.size()) == sep
            && sep.find_first_not_of(" \t") != std::string_view::npos)
            line.remove_suffix(sep.size());
        else
            return line;
    }
}

std::size_t countFields(std::string_view line, std::string_view sep)
{
    if (sep.empty()) {
        FieldCursor c(line, sep);
        std::size_t k = 0;
        while (c.next())
            ++k;
        return k;
    }
    if (sep.size() == 1)
        return static_cast<std::size_t>(std::count(line.begin(), line.end(), sep[0])) + 1;
    std::size_t k = 1;
    for (std::size_t p = line.find(sep); p != std::string_view::npos; p = line.find(sep, p + sep.size()))
        ++k;
    return k;
}

std::optional<double> parseNumber(std::string_view s)
{
    s = trim(s);
    if (s.empty())
        return std::nullopt;
    if (s[0] == '+') {
        s.remove_prefix(1);
        if (s.empty() || s[0] == '-' || s[0] == '+')
            return std::nullopt;
    }
    double v = 0.0;
    const char* end = s.data() + s.size();
    const auto r = std::from_chars(s.data(), end, v, std::chars_format::general);
    if (r.ec == std::errc::result_out_of_range) {
        // Values beyond double range: treat as not a usable number.
        return std::nullopt;
    }
    if (r.ec != std::errc() || r.ptr != end)
        return std::nullopt;
    return v;
}

std::optional<std::int64_t> parseInteger(std::string_view s)
{
    const auto v = parseNumber(s);
    if (!v || !std::isfinite(*v) || std::floor(*v) != *v || std::fabs(*v) > 9007199254740992.0)
        return std::nullopt;
    return static_cast<std::int64_t>(*v);
}

bool isMissingCell(std::string_view s)
{
    s = trim(s);
    if (s.empty())
        return true;
    if (s[0] == '-' || s[0] == '+')
        s.remove_prefix(1);
    return equalsNoCase(s, "nan");
}

std::string excerpt(std::string_view cell)
{
    return std::string(trim(cell).substr(0, 40));
}

void failNotNumber(std::int64_t line, std::string_view what, std::size_t index, std::string_view cell)
{
    fail(ErrorCode::Malformed, line,
        std::string(what) + " " + std::to_string(index + 1) + " ('" + excerpt(cell) + "') is not a number");
}

std::size_t usedCells(const std::vector<std::string_view>& cells, std::size_t keep)
{
    std::size_t used = cells.size();
    while (used > keep && trim(cells[used - 1]).empty())
        --used;
    return used;
}

void checkRowBudget(std::size_t perRow, std::size_t rows, std::size_t budget, std::int64_t line, std::string_view what)
{
    if (perRow > budget / (rows + 1))
        fail(
            ErrorCode::Malformed, line, "more frames and " + std::string(what) + " than the size of the file can hold");
}

bool readPoint(const std::vector<std::string_view>& cells, std::size_t first, std::int64_t line, std::string_view what,
    bool stopAtMissing, double v[3])
{
    bool ok = true;
    for (std::size_t a = 0; a < 3; ++a) {
        const std::size_t c = first + a;
        if (c >= cells.size() || isMissingCell(cells[c])) {
            ok = false;
            if (stopAtMissing)
                break;
            continue;
        }
        const auto num = parseNumber(cells[c]);
        if (!num)
            failNotNumber(line, what, c, cells[c]);
        v[a] = *num;
    }
    return ok;
}

bool appendSample(Trajectory& t, const double v[3], bool ok)
{
    if (ok && !(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2])))
        ok = false;
    t.x.push_back(ok ? v[0] : 0.0);
    t.y.push_back(ok ? v[1] : 0.0);
    t.z.push_back(ok ? v[2] : 0.0);
    t.valid.push_back(ok ? 1 : 0);
    return ok;
}

void addMarker(std::vector<Marker>& markers, std::string label)
{
    Marker m;
    m.label = std::move(label);
    markers.push_back(std::move(m));
}

std::string unlabeledName(std::size_t index)
{
    return "Unlabel#" + std::to_string(index + 1);
}

std::string escapeLabel(std::string_view label, std::string_view separator)
{
    static const char* hex = "0123456789ABCDEF";
    std::size_t b = 0, e = label.size();
    while (b < e && label[b] == ' ')
        ++b;
    while (e > b && label[e - 1] == ' ')
        --e;
    std::string out;
    out.reserve(label.size());
    for (std::size_t i = 0; i < label.size(); ++i) {
        const char c = label[i];
        const auto u = static_cast<unsigned char>(c);
        if (c == '\\')
            out += "\\\\";
        else if (c == '\n')
            out += "\\n";
        else if (c == '\r')
            out += "\\r";
        else if (c == '\t')
            out += "\\t";
        else if (u < 0x20 || u == 0x7F || separator.find(c) != std::string_view::npos
            || (c == ' ' && (i < b || i >= e))) {
            out += "\\x";
            out.push_back(hex[u >> 4]);
            out.push_back(hex[u & 0xF]);
        } else {
            out.push_back(c);
        }
    }
    return out;
}

static int hexDigit(char c)
{
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    if (c >= 'A' && c <= 'F')
        return c - 'A' + 10;
    return -1;
}

std::string unescapeLabel(std::string_view field)
{
    if (field.find('\\') == std::string_view::npos)
        return std::string(field);
    std::string out;
    out.reserve(field.size());
    for (std::size_t i = 0; i < field.size(); ++i) {
        const char c = field[i];
        if (c != '\\' || i + 1 >= field.size()) {
            out.push_back(c);
            continue;
        }
        const char n = field[i + 1];
        if (n == '\\' || n == 'n' || n == 'r' || n == 't') {
            out.push_back(n == 'n' ? '\n' : n == 'r' ? '\r' : n == 't' ? '\t' : '\\');
            ++i;
        } else if (n == 'x' && i + 3 < field.size() && hexDigit(field[i + 2]) >= 0 && hexDigit(field[i + 3]) >= 0) {
            out.push_back(static_cast<char>(hexDigit(field[i + 2]) * 16 + hexDigit(field[i + 3])));
            i += 3;
        } else {
            out.push_back(c);
        }
    }
    return out;
}

const std::vector<double>* keptTimes(const Trial& trial)
{
    if (!trial.text || trial.text->times.size() != trial.frameCount())
        return nullptr;
    for (const double t : trial.text->times)
        if (!std::isfinite(t))
            return nullptr;
    return &trial.text->times;
}

Status checkFrameNumbers(const Trial& trial, std::string_view format)
{
    const std::int64_t first = trial.firstFrame;
    const auto frames = static_cast<std::int64_t>(std::min<std::size_t>(trial.frameCount(), std::size_t { 1 } << 62));
    if (first < -kMaxTextFrameNumber || first > kMaxTextFrameNumber || frames > kMaxTextFrameNumber - first)
        return makeError(ErrorCode::Unsupported,
            std::string(format) + " cannot hold this trial's frame numbers (first frame " + std::to_string(first) + ", "
                + std::to_string(frames) + " frames): frame numbers beyond +-" + std::to_string(kMaxTextFrameNumber)
                + " would not read back");
    return Ok {};
}

bool writableSample(const Trajectory& t, std::size_t i)
{
    return i < t.frameCount() && t.valid[i] && std::isfinite(t.x[i]) && std::isfinite(t.y[i]) && std::isfinite(t.z[i]);
}

bool writeCancelled(const WriteOptions& options, std::size_t frame, std::size_t frames)
{
    return options.progress && (frame & 0xFFFF) == 0xFFFF
        && !options.progress(static_cast<double>(frame) / static_cast<double>(frames));
}

void appendFixedShortest(std::string& out, double v)
{
    char buf[400];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
    if (r.ec == std::errc())
        out.append(buf, r.ptr);
    else
        appendShortest(out, v);
}

void appendShortest(std::string& out, double v)
{
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

void appendGeneral(std::string& out, double v, int precision)
{
    if (precision < 1)
        precision = 1;
    if (precision > 17)
        precision = 17;
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, precision);
    out.append(buf, r.ptr);
}

void appendCoordinateText(std::string& out, double v, int precision)
{
    if (precision <= kExactPrecision)
        appendShortest(out, v);
    else
        appendGeneral(out, v, precision);
}

double roundToSignificant(double v, int precision)
{
    std::string s;
    appendGeneral(s, v, precision);
    double r = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), r);
    return ec == std::errc() && end == s.data() + s.size() ? r : v;
}

void appendInteger(std::string& out, std::int64_t v)
{
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

void appendBytes(std::vector<std::byte>& out, std::string_view s)
{
    const auto* p = reinterpret_cast<const std::byte*>(s.data());
    out.insert(out.end(), p, p + s.size());
}

std::size_t sampleBudget(std::size_t fileBytes)
{
    constexpr std::size_t kFloor = std::size_t { 1 } << 20;
    constexpr std::size_t kPerByte = 4;
    if (fileBytes > (std::numeric_limits<std::size_t>::max() - kFloor) / kPerByte)
        return std::numeric_limits<std::size_t>::max();
    return kFloor + kPerByte * fileBytes;
}

void growMissing(std::vector<Marker>& markers, std::size_t frames)
{
    for (auto& m : markers)
        m.traj.resize(frames);
}

double rateFromTimes(double firstTime, double lastTime, std::size_t frames)
{
    if (frames < 2 || !std::isfinite(firstTime) || !std::isfinite(lastTime) || !(lastTime > firstTime))
        return 0.0;
    const double rate = static_cast<double>(frames - 1) / (lastTime - firstTime);
    if (!std::isfinite(rate) || rate <= 0 || rate > 1e7)
        return 0.0;
    const double whole = std::round(rate);
    if (whole > 0 && std::fabs(rate - whole) <= 1e-3 * whole)
        return whole;
    return std::round(rate * 1000.0) / 1000.0;
}

std::string formatRate(double rate)
{
    std::string s;
    appendGeneral(s, rate, 10);
    return s;
}

std::string baseName(const std::string& path)
{
    const auto slash = path.find_last_of("/\\");
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

} // namespace trajfill::text
