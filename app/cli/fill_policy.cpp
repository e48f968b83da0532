// SPDX-License-Identifier: GPL-3.0-or-later
#include "fill_policy.h"

#include <trajfill/fill/fill_method.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>

namespace trajfill::cli {

namespace {

using nlohmann::json;

struct Parser
{
    std::string name;

    Error error(const std::string& where, const std::string& what) const
    {
        return makeError(ErrorCode::InvalidArgument, name + ": " + where + ": " + what);
    }

    Status knownKeys(const json& o, const std::string& where, const std::set<std::string>& keys) const
    {
        for (auto it = o.begin(); it != o.end(); ++it)
            if (!keys.count(it.key())) {
                std::string list;
                for (const auto& k : keys)
                    list += (list.empty() ? "" : ", ") + k;
                return error(where, "unknown field \"" + it.key() + "\" (known: " + list + ")");
            }
        return Ok {};
    }

    Result<std::int64_t> frames(const json& v, const std::string& where) const
    {
        if (!v.is_number_integer() || v.get<std::int64_t>() < 0)
            return error(where, "must be a whole number of frames, 0 or more");
        return v.get<std::int64_t>();
    }

    Result<bool> flag(const json& v, const std::string& where) const
    {
        if (!v.is_boolean())
            return error(where, "must be true or false");
        return v.get<bool>();
    }

    Result<std::vector<std::string>> labels(const json& v, const std::string& where) const
    {
        std::vector<std::string> out;
        if (!v.is_array())
            return error(where, "must be a list of marker names");
        for (const json& item : v) {
            if (!item.is_string())
                return error(where, "must be a list of marker names");
            out.push_back(item.get<std::string>());
        }
        return out;
    }

    /// "method" and "params" of `o` (the policy or a rule) into method/params.
    Status methodAndParams(const json& o, const std::string& where, std::string& method, ParamValues& params) const
    {
        const auto m = o.find("method");
        if (m == o.end() || !m->is_string())
            return error(where, "needs \"method\": a fill method id (trajfill-cli methods lists them)");
        method = m->get<std::string>();
        const FillMethod* fm = builtinFillMethods().find(method);
        if (!fm)
            return error(where, "unknown method \"" + method + "\"");
        const auto p = o.find("params");
        if (p == o.end())
            return Ok {};
        if (!p->is_object())
            return error(where + ".params", "must be an object of parameter values");
        for (auto it = p->begin(); it != p->end(); ++it) {
            std::string value;
            if (it->is_string())
                value = it->get<std::string>();
            else if (it->is_boolean())
                value = it->get<bool>() ? "true" : "false";
            else if (it->is_number_integer())
                value = std::to_string(it->get<std::int64_t>());
            else if (it->is_number()) {
                const double d = it->get<double>();
                if (!std::isfinite(d))
                    return error(where + ".params." + it.key(), "is not a finite number");
                value = it.value().dump(); // JSON's own shortest text of the number
            } else
                return error(where + ".params." + it.key(), "must be a string, number or true/false");
            if (auto st = validateParam(*fm, it.key(), value); !st)
                return error(where + ".params", st.error().message);
            params.set(it.key(), value);
        }
        return Ok {};
    }
};

} // namespace

Result<FillPolicy> parseFillPolicy(const std::string& text, const std::string& name)
{
    const Parser P { name };
    json doc;
    try {
        doc = json::parse(text);
    } catch (const json::parse_error& e) {
        return makeError(ErrorCode::InvalidArgument, name + ": not valid JSON (" + e.what() + ")");
    }
    if (!doc.is_object())
        return P.error("the policy", "must be a JSON object");
    if (auto st = P.knownKeys(doc, "the policy",
            { "comment", "method", "params", "rules", "max_gap", "hold_ends", "suspect", "include_donors",
                "exclude_donors" });
        !st)
        return st.error();
    FillPolicy policy;
    BatchFillOptions& o = policy.options;
    if (doc.contains("method") || doc.contains("params")) {
        if (auto st = P.methodAndParams(doc, "the policy", o.method, o.params); !st)
            return st.error();
    } else if (!doc.contains("rules")) {
        return P.error("the policy", "needs a \"method\" or \"rules\"");
    } else {
        o.method = "auto"; // gaps no rule covers
    }
    if (const auto r = doc.find("rules"); r != doc.end()) {
        if (!r->is_array())
            return P.error("rules", "must be a list of rules");
        std::size_t i = 0;
        for (const json& rule : *r) {
            const std::string where = "rules[" + std::to_string(i++) + "]";
            if (!rule.is_object())
                return P.error(where, "must be an object");
            if (auto st = P.knownKeys(rule, where, { "comment", "min_frames", "max_frames", "method", "params" }); !st)
                return st.error();
            MethodRule mr;
            if (rule.contains("min_frames")) {
                auto v = P.frames(rule["min_frames"], where + ".min_frames");
                if (!v)
                    return v.error();
                mr.minFrames = *v;
            }
            if (rule.contains("max_frames")) {
                auto v = P.frames(rule["max_frames"], where + ".max_frames");
                if (!v)
                    return v.error();
                mr.maxFrames = *v;
            }
            if (mr.maxFrames > 0 && mr.maxFrames < mr.minFrames)
                return P.error(where, "max_frames is below min_frames: the rule matches no gap");
            if (auto st = P.methodAndParams(rule, where, mr.method, mr.params); !st)
                return st.error();
            o.rules.push_back(std::move(mr));
        }
    }
    if (doc.contains("max_gap")) {
        auto v = P.frames(doc["max_gap"], "max_gap");
        if (!v)
            return v.error();
        o.maxGapFrames = *v;
    }
    if (doc.contains("hold_ends")) {
        auto v = P.flag(doc["hold_ends"], "hold_ends");
        if (!v)
            return v.error();
        o.holdEnds = *v;
    }
    if (doc.contains("suspect")) {
        const json& s = doc["suspect"];
        if (!s.is_string() || (s != "skip" && s != "fill"))
            return P.error("suspect", "must be \"skip\" (leave suspect gaps missing, the default) or \"fill\"");
        o.fillSuspect = s == "fill";
    }
    for (const auto& [key, list] : { std::pair { "include_donors", &policy.includeDonors },
             std::pair { "exclude_donors", &policy.excludeDonors } })
        if (doc.contains(key)) {
            auto v = P.labels(doc[key], key);
            if (!v)
                return v.error();
            *list = std::move(*v);
        }
    return policy;
}

Result<FillPolicy> readFillPolicy(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return makeError(ErrorCode::InvalidArgument, path + ": the policy file cannot be opened");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.size() > (1u << 20))
        return makeError(ErrorCode::InvalidArgument, path + ": too large for a policy file (over 1 MB)");
    return parseFillPolicy(text, path);
}

} // namespace trajfill::cli
