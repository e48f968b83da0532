// SPDX-License-Identifier: GPL-3.0-or-later
#include <trajfill/fill/fill_method.h>

#include <charconv>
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

void FillRegistry::add(std::unique_ptr<FillMethod> method)
{
    m_methods.push_back(std::move(method));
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
