// SPDX-License-Identifier: GPL-3.0-or-later
#include <trajfill/fill/fill_method.h>

#include <charconv>
#include <cstdlib>

namespace trajfill {

std::string ParamValues::text(const std::string& key, const std::string& fallback) const
{
    auto it = m_values.find(key);
    return it == m_values.end() ? fallback : it->second;
}

double ParamValues::number(const std::string& key, double fallback) const
{
    auto it = m_values.find(key);
    if (it == m_values.end() || it->second.empty())
        return fallback;
    char* end = nullptr;
    const double v = std::strtod(it->second.c_str(), &end);
    return (end && *end == '\0') ? v : fallback;
}

std::int64_t ParamValues::integer(const std::string& key, std::int64_t fallback) const
{
    auto it = m_values.find(key);
    if (it == m_values.end())
        return fallback;
    std::int64_t v = 0;
    const auto& s = it->second;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return (ec == std::errc() && p == s.data() + s.size()) ? v : fallback;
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
