// SPDX-License-Identifier: GPL-3.0-or-later
// A small streaming JSON writer for the CLI's --json output (stable key order). Strings are always valid UTF-8:
// well-formed UTF-8 passes through, and each byte that is not part of well-formed UTF-8 (a label written in
// Latin-1 or Windows-1252, a corrupt file) is transcoded as the Latin-1 character of that value, so "M\xfcller"
// reads "Müller". Control characters (C0, DEL, C1) are written as \u escapes.
#pragma once

#include "safe_text.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

namespace trajfill::cli {

class JsonWriter
{
public:
    explicit JsonWriter(std::ostream& out)
        : m_out(out)
    {
    }

    JsonWriter& beginObject()
    {
        value();
        m_out << '{';
        m_first.push_back(true);
        return *this;
    }
    JsonWriter& endObject()
    {
        m_first.pop_back();
        m_out << '}';
        return *this;
    }
    JsonWriter& beginArray()
    {
        value();
        m_out << '[';
        m_first.push_back(true);
        return *this;
    }
    JsonWriter& endArray()
    {
        m_first.pop_back();
        m_out << ']';
        return *this;
    }

    JsonWriter& key(const std::string& k)
    {
        comma();
        string(k);
        m_out << ':';
        m_afterKey = true;
        return *this;
    }

    JsonWriter& str(const std::string& s)
    {
        value();
        string(s);
        return *this;
    }
    JsonWriter& num(double v)
    {
        value();
        if (!std::isfinite(v)) {
            m_out << "null";
        } else {
            char buf[32];
            std::snprintf(buf, sizeof buf, "%.10g", v);
            m_out << buf;
        }
        return *this;
    }
    JsonWriter& integer(std::int64_t v)
    {
        value();
        m_out << v;
        return *this;
    }
    JsonWriter& boolean(bool v)
    {
        value();
        m_out << (v ? "true" : "false");
        return *this;
    }
    JsonWriter& null()
    {
        value();
        m_out << "null";
        return *this;
    }

    template <typename T>
    JsonWriter& field(const std::string& k, const T& v);

private:
    void comma()
    {
        if (!m_first.empty()) {
            if (!m_first.back())
                m_out << ',';
            m_first.back() = false;
        }
    }
    void value()
    {
        if (m_afterKey) {
            m_afterKey = false;
            return;
        }
        comma();
    }
    void string(const std::string& s)
    {
        m_out << '"';
        for (std::size_t i = 0; i < s.size();) {
            std::uint32_t cp = 0;
            std::size_t len = utf8Sequence(s, i, cp);
            const bool latin1 = len == 0;
            if (latin1) {
                cp = static_cast<unsigned char>(s[i]);
                len = 1;
            }
            switch (cp) {
            case '"': m_out << "\\\""; break;
            case '\\': m_out << "\\\\"; break;
            case '\n': m_out << "\\n"; break;
            case '\r': m_out << "\\r"; break;
            case '\t': m_out << "\\t"; break;
            default:
                if (cp < 0x20 || (cp >= 0x7f && cp <= 0x9f)) {
                    char buf[8];
                    std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(cp));
                    m_out << buf;
                } else if (latin1) {
                    m_out << static_cast<char>(0xc0 | (cp >> 6)) << static_cast<char>(0x80 | (cp & 0x3f));
                } else {
                    m_out.write(s.data() + i, static_cast<std::streamsize>(len));
                }
            }
            i += len;
        }
        m_out << '"';
    }

    std::ostream& m_out;
    std::vector<bool> m_first;
    bool m_afterKey = false;
};

template <>
inline JsonWriter& JsonWriter::field(const std::string& k, const std::string& v)
{
    return key(k).str(v);
}
template <>
inline JsonWriter& JsonWriter::field(const std::string& k, const double& v)
{
    return key(k).num(v);
}
template <>
inline JsonWriter& JsonWriter::field(const std::string& k, const std::int64_t& v)
{
    return key(k).integer(v);
}
template <>
inline JsonWriter& JsonWriter::field(const std::string& k, const bool& v)
{
    return key(k).boolean(v);
}

} // namespace trajfill::cli
