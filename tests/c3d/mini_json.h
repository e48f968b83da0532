// SPDX-License-Identifier: GPL-3.0-or-later
// A small JSON reader for test oracles (facts-ezc3d.json): objects, arrays, strings (with \uXXXX
// escapes to UTF-8), numbers, true/false/null. Throws std::runtime_error on malformed input.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace trajfill::test {

struct Json
{
    enum class Kind { Null, Bool, Number, String, Array, Object } kind = Kind::Null;
    bool b = false;
    double num = 0.0;
    std::string str;
    std::vector<Json> arr;
    std::map<std::string, Json> obj;

    bool isNull() const { return kind == Kind::Null; }
    bool has(const std::string& k) const { return kind == Kind::Object && obj.count(k) != 0; }
    const Json& operator[](const std::string& k) const
    {
        const auto it = obj.find(k);
        if (kind != Kind::Object || it == obj.end())
            throw std::runtime_error("JSON: no key " + k);
        return it->second;
    }
    const Json& operator[](std::size_t i) const { return arr.at(i); }
    std::size_t size() const { return kind == Kind::Array ? arr.size() : obj.size(); }

    static Json parse(const std::string& text)
    {
        std::size_t pos = 0;
        Json j = parseValue(text, pos);
        skipWs(text, pos);
        if (pos != text.size())
            throw std::runtime_error("JSON: trailing characters at " + std::to_string(pos));
        return j;
    }

private:
    static void skipWs(const std::string& s, std::size_t& p)
    {
        while (p < s.size() && (s[p] == ' ' || s[p] == '\n' || s[p] == '\r' || s[p] == '\t'))
            ++p;
    }
    static void appendUtf8(std::string& out, std::uint32_t cp)
    {
        if (cp < 0x80) {
            out.push_back(static_cast<char>(cp));
        } else if (cp < 0x800) {
            out.push_back(static_cast<char>(0xC0 | (cp >> 6)));
            out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
        } else if (cp < 0x10000) {
            out.push_back(static_cast<char>(0xE0 | (cp >> 12)));
            out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
            out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
        } else {
            out.push_back(static_cast<char>(0xF0 | (cp >> 18)));
            out.push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
            out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
            out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
        }
    }
    static std::string parseString(const std::string& s, std::size_t& p)
    {
        if (s[p] != '"')
            throw std::runtime_error("JSON: expected string at " + std::to_string(p));
        ++p;
        std::string out;
        while (p < s.size() && s[p] != '"') {
            char c = s[p++];
            if (c != '\\') {
                out.push_back(c);
                continue;
            }
            if (p >= s.size())
                break;
            c = s[p++];
            switch (c) {
            case 'n': out.push_back('\n'); break;
            case 't': out.push_back('\t'); break;
            case 'r': out.push_back('\r'); break;
            case 'b': out.push_back('\b'); break;
            case 'f': out.push_back('\f'); break;
            case 'u': {
                auto hex4 = [&](std::size_t at) {
                    return static_cast<std::uint32_t>(std::stoul(s.substr(at, 4), nullptr, 16));
                };
                std::uint32_t cp = hex4(p);
                p += 4;
                if (cp >= 0xD800 && cp < 0xDC00 && p + 6 <= s.size() && s[p] == '\\' && s[p + 1] == 'u') {
                    const std::uint32_t lo = hex4(p + 2);
                    p += 6;
                    cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
                }
                appendUtf8(out, cp);
                break;
            }
            default: out.push_back(c);
            }
        }
        if (p >= s.size())
            throw std::runtime_error("JSON: unterminated string");
        ++p;
        return out;
    }
    static Json parseValue(const std::string& s, std::size_t& p)
    {
        skipWs(s, p);
        if (p >= s.size())
            throw std::runtime_error("JSON: unexpected end");
        Json j;
        const char c = s[p];
        if (c == '{') {
            j.kind = Kind::Object;
            ++p;
            skipWs(s, p);
            if (s[p] == '}') {
                ++p;
                return j;
            }
            while (true) {
                skipWs(s, p);
                std::string k = parseString(s, p);
                skipWs(s, p);
                if (s[p++] != ':')
                    throw std::runtime_error("JSON: expected ':' at " + std::to_string(p));
                j.obj[k] = parseValue(s, p);
                skipWs(s, p);
                if (s[p] == ',') {
                    ++p;
                    continue;
                }
                if (s[p++] != '}')
                    throw std::runtime_error("JSON: expected '}' at " + std::to_string(p));
                return j;
            }
        }
        if (c == '[') {
            j.kind = Kind::Array;
            ++p;
            skipWs(s, p);
            if (s[p] == ']') {
                ++p;
                return j;
            }
            while (true) {
                j.arr.push_back(parseValue(s, p));
                skipWs(s, p);
                if (s[p] == ',') {
                    ++p;
                    continue;
                }
                if (s[p++] != ']')
                    throw std::runtime_error("JSON: expected ']' at " + std::to_string(p));
                return j;
            }
        }
        if (c == '"') {
            j.kind = Kind::String;
            j.str = parseString(s, p);
            return j;
        }
        if (s.compare(p, 4, "true") == 0) {
            j.kind = Kind::Bool;
            j.b = true;
            p += 4;
            return j;
        }
        if (s.compare(p, 5, "false") == 0) {
            j.kind = Kind::Bool;
            p += 5;
            return j;
        }
        if (s.compare(p, 4, "null") == 0) {
            p += 4;
            return j;
        }
        if (s.compare(p, 3, "NaN") == 0) {
            j.kind = Kind::Number;
            j.num = std::numeric_limits<double>::quiet_NaN();
            p += 3;
            return j;
        }
        std::size_t used = 0;
        j.kind = Kind::Number;
        j.num = std::stod(s.substr(p, 40), &used);
        p += used;
        return j;
    }
};

} // namespace trajfill::test
