// SPDX-License-Identifier: GPL-3.0-or-later
#include <trajfill/fill/fill_method.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <memory>
#include <system_error>

namespace trajfill {

std::string ParamValues::text(const std::string& key, const std::string& fallback) const
{
    auto it = m_values.find(key);
    return it == m_values.end() ? fallback : it->second;
}

namespace {

/// from_chars does not take the leading '+' strtod accepted ("+0.5"); skip one, but not "+-1".
const char* skipPlus(const std::string& s)
{
    const char* p = s.data();
    if (s.size() > 1 && p[0] == '+' && p[1] != '-' && p[1] != '+')
        ++p;
    return p;
}

} // namespace

// std::from_chars, not strtod/strtoll: they follow the C locale, which Qt sets from the user's
// environment in the editor, so under a comma-decimal locale "0.02" would not parse. Parameter
// text is always written with a '.' (ParamSpec defaults, the CLI, QString::number).
double ParamValues::number(const std::string& key, double fallback) const
{
    auto it = m_values.find(key);
    if (it == m_values.end() || it->second.empty())
        return fallback;
    const auto& s = it->second;
    const char* end = s.data() + s.size();
    double v = 0.0;
    auto [p, ec] = std::from_chars(skipPlus(s), end, v);
    return (ec == std::errc() && p == end) ? v : fallback;
}

std::int64_t ParamValues::integer(const std::string& key, std::int64_t fallback) const
{
    auto it = m_values.find(key);
    if (it == m_values.end() || it->second.empty())
        return fallback;
    const auto& s = it->second;
    const char* end = s.data() + s.size();
    std::int64_t v = 0;
    auto [p, ec] = std::from_chars(skipPlus(s), end, v);
    return (ec == std::errc() && p == end) ? v : fallback;
}

bool ParamValues::flag(const std::string& key, bool fallback) const
{
    auto it = m_values.find(key);
    if (it == m_values.end())
        return fallback;
    const auto& s = it->second;
    if (s == "1" || s == "true" || s == "yes" || s == "on")
        return true;
    if (s == "0" || s == "false" || s == "no" || s == "off")
        return false;
    return fallback;
}

std::vector<std::string> ParamValues::list(const std::string& key) const
{
    std::vector<std::string> out;
    const std::string s = text(key);
    std::size_t start = 0;
    while (start <= s.size() && !s.empty()) {
        const auto comma = s.find(',', start);
        std::string item = s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        if (!item.empty())
            out.push_back(item);
        if (comma == std::string::npos)
            break;
        start = comma + 1;
    }
    return out;
}

namespace {

/// printf %.<decimals>f in C-locale form, for the ranges in messages.
std::string fixed(double v, int decimals)
{
    char buf[400];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
    return r.ec == std::errc() ? std::string(buf, r.ptr) : std::string();
}

std::string joined(const std::vector<std::string>& items, const char* sep)
{
    std::string out;
    for (const auto& s : items)
        out += (out.empty() ? "" : sep) + s;
    return out;
}

/// The whole text is a number as ParamValues::number (Double) or ParamValues::integer (Int) reads it.
bool parsesAs(ParamSpec::Kind kind, const std::string& text, double& v)
{
    const char* end = text.data() + text.size();
    if (kind == ParamSpec::Kind::Int) {
        std::int64_t i = 0;
        const auto [p, ec] = std::from_chars(skipPlus(text), end, i);
        v = static_cast<double>(i);
        return ec == std::errc() && p == end && !text.empty();
    }
    const auto [p, ec] = std::from_chars(skipPlus(text), end, v);
    return ec == std::errc() && p == end && !text.empty() && std::isfinite(v);
}

} // namespace

Status validateParam(const FillMethod& method, const std::string& key, const std::string& value)
{
    const auto specs = method.parameters();
    const auto it = std::find_if(specs.begin(), specs.end(), [&](const ParamSpec& p) { return p.key == key; });
    if (it == specs.end()) {
        std::vector<std::string> keys;
        keys.reserve(specs.size());
        for (const auto& p : specs)
            keys.push_back(p.key);
        return makeError(ErrorCode::InvalidArgument,
            "method " + method.id() + " has no parameter '" + key + "'"
                + (keys.empty() ? " (it takes none)" : " (it takes: " + joined(keys, ", ") + ")"));
    }
    switch (it->kind) {
    case ParamSpec::Kind::Int:
    case ParamSpec::Kind::Double: {
        const bool integer = it->kind == ParamSpec::Kind::Int;
        double v = 0.0;
        if (!parsesAs(it->kind, value, v) || v < it->min || v > it->max)
            return makeError(ErrorCode::InvalidArgument,
                "parameter " + key + " must be " + (integer ? "an integer" : "a number") + " from "
                    + fixed(it->min, integer ? 0 : 4) + " to " + fixed(it->max, integer ? 0 : 4));
        break;
    }
    case ParamSpec::Kind::Bool: {
        ParamValues probe;
        probe.set(key, value);
        if (probe.flag(key, false) != probe.flag(key, true))
            return makeError(ErrorCode::InvalidArgument, "parameter " + key + " must be true or false");
        break;
    }
    case ParamSpec::Kind::Choice:
        if (std::find(it->choices.begin(), it->choices.end(), value) == it->choices.end())
            return makeError(
                ErrorCode::InvalidArgument, "parameter " + key + " must be one of: " + joined(it->choices, ", "));
        break;
    case ParamSpec::Kind::Marker:
    case ParamSpec::Kind::MarkerList: break;
    }
    return Ok {};
}

Status validateParams(const FillMethod& method, const ParamValues& values)
{
    for (const auto& [key, value] : values.all())
        if (auto st = validateParam(method, key, value); !st)
            return st;
    return Ok {};
}

Status validateMarkerParams(const FillMethod& method, const ParamValues& values, const Trial& trial)
{
    for (const auto& spec : method.parameters()) {
        if (spec.kind != ParamSpec::Kind::Marker && spec.kind != ParamSpec::Kind::MarkerList)
            continue;
        if (!values.has(spec.key))
            continue;
        for (const auto& label : values.list(spec.key))
            if (label != "auto" && trial.findMarker(label) < 0)
                return makeError(
                    ErrorCode::InvalidArgument, "parameter " + spec.key + ": no marker named '" + label + "'");
    }
    return Ok {};
}

namespace {

/// The one finite check every fill passes before it becomes a patch: the patch covers the gap and
/// every coordinate is finite. A non-finite result (inf or NaN from a degenerate fit, a division by
/// zero, bad data) is a refusal with the reason, never "filled".
Result<FillOutcome> checkFinite(const FillMethod& method, const FillRequest& request, Result<FillOutcome> result)
{
    if (!result)
        return result;
    const TrajectoryPatch& p = result->patch;
    const auto n = static_cast<std::size_t>(std::max<std::int64_t>(0, request.gap.size()));
    if (p.x.size() != n || p.y.size() != n || p.z.size() != n)
        return makeError(ErrorCode::Refused,
            "method " + method.id() + " returned " + std::to_string(p.x.size()) + " samples for a gap of "
                + std::to_string(n) + " frames; not filled");
    std::size_t bad = 0, firstBad = n;
    double badValue = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        for (const double v : { p.x[i], p.y[i], p.z[i] }) {
            if (std::isfinite(v))
                continue;
            if (bad == 0) {
                firstBad = i;
                badValue = v;
            }
            ++bad;
            break;
        }
    }
    if (bad == 0)
        return result;
    const std::string what = std::isnan(badValue) ? "NaN" : (badValue > 0 ? "+inf" : "-inf");
    const std::int64_t frame = request.trial
        ? request.trial->toFileFrame(request.gap.begin + static_cast<std::int64_t>(firstBad))
        : request.gap.begin + static_cast<std::int64_t>(firstBad);
    return makeError(ErrorCode::Refused,
        "method " + method.id() + " computed a non-finite coordinate (" + what + ") for " + std::to_string(bad)
            + " of the " + std::to_string(n) + " frames, first at frame " + std::to_string(frame) + "; not filled");
}

/// A registered method as the rest of TrajFill sees it: the method itself, with checkFinite on
/// every result (so the editor, the CLI, batch fills, evaluation and auto's candidates all get it).
class FiniteChecked final : public FillMethod
{
public:
    explicit FiniteChecked(std::unique_ptr<FillMethod> inner)
        : m_inner(std::move(inner))
    {
    }
    std::string id() const override { return m_inner->id(); }
    std::string displayName() const override { return m_inner->displayName(); }
    std::string description() const override { return m_inner->description(); }
    std::vector<ParamSpec> parameters() const override { return m_inner->parameters(); }
    FillRequirements requirements(const ParamValues& params, std::int64_t gapLength) const override
    {
        return m_inner->requirements(params, gapLength);
    }
    Result<FillOutcome> fill(const FillRequest& request) const override
    {
        return checkFinite(*m_inner, request, m_inner->fill(request));
    }

private:
    std::unique_ptr<FillMethod> m_inner;
};

} // namespace

void FillRegistry::add(std::unique_ptr<FillMethod> method)
{
    if (!method)
        return;
    m_methods.push_back(std::make_unique<FiniteChecked>(std::move(method)));
}

const FillMethod* FillRegistry::find(const std::string& id) const
{
    for (const auto& m : m_methods)
        if (m->id() == id)
            return m.get();
    return nullptr;
}

std::vector<std::string> FillRegistry::ids() const
{
    std::vector<std::string> out;
    for (const auto& m : m_methods)
        out.push_back(m->id());
    return out;
}

const FillRegistry& builtinFillMethods()
{
    static const FillRegistry registry = [] {
        FillRegistry r;
        registerBuiltinFillMethods(r);
        return r;
    }();
    return registry;
}

} // namespace trajfill
