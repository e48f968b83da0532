// SPDX-License-Identifier: GPL-3.0-or-later
#include <trajfill/eval/evaluation_csv.h>

#include <charconv>
#include <cmath>

namespace trajfill {

namespace {

/// printf %.6g in C-locale form (std::to_chars does not follow the locale); empty when not finite.
void appendNumber(std::string& out, double v)
{
    if (!std::isfinite(v))
        return;
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 6);
    out.append(buf, r.ptr);
}

void appendInteger(std::string& out, long long v)
{
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

} // namespace

std::string csvField(const std::string& text)
{
    if (text.find_first_of(",\"\n\r") == std::string::npos)
        return text;
    std::string q = "\"";
    for (char c : text) {
        if (c == '"')
            q += '"';
        q += c;
    }
    return q + '"';
}

std::string evaluationCsv(const EvalReport& report)
{
    std::string s = kEvaluationCsvHeader;
    s += '\n';
    for (const EvalStats& st : report.stats) {
        s += csvField(st.markerLabel);
        s += ',';
        s += csvField(st.method);
        s += ',';
        appendInteger(s, st.gapFrames);
        s += ',';
        appendNumber(s, st.gapMs);
        s += ',';
        appendInteger(s, st.gaps);
        s += ',';
        appendInteger(s, st.failures);
        for (const double v : { st.meanMm, st.rmseMm, st.medianMm, st.p95Mm, st.maxMm }) {
            s += ',';
            appendNumber(s, v);
        }
        s += ',';
        appendInteger(s, st.simultaneous);
        s += '\n';
    }
    return s;
}

} // namespace trajfill
