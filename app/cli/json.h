// SPDX-License-Identifier: GPL-3.0-or-later
// A small streaming JSON writer for the CLI's --json output (stable key order, UTF-8 passthrough).
#pragma once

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
        for (unsigned char c : s) {
            switch (c) {
            case '"': m_out << "\\\""; break;
            case '\\': m_out << "\\\\"; break;
            case '\n': m_out << "\\n"; break;
            case '\r': m_out << "\\r"; break;
            case '\t': m_out << "\\t"; break;
            default:
                if (c < 0x20) {
                    char buf[8];
                    std::snprintf(buf, sizeof buf, "\\u%04x", c);
                    m_out << buf;
                } else {
                    m_out << static_cast<char>(c);
                }
            }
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
