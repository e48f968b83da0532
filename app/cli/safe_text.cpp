// SPDX-License-Identifier: GPL-3.0-or-later
#include "safe_text.h"

#include <cstdio>

namespace trajfill::cli {

std::size_t utf8Sequence(std::string_view s, std::size_t i, std::uint32_t& codePoint)
{
    const auto b = static_cast<unsigned char>(s[i]);
    if (b < 0x80) {
        codePoint = b;
        return 1;
    }
    std::size_t len = 0;
    std::uint32_t cp = 0, min = 0;
    if ((b & 0xe0) == 0xc0) {
        len = 2, cp = b & 0x1fu, min = 0x80;
    } else if ((b & 0xf0) == 0xe0) {
        len = 3, cp = b & 0x0fu, min = 0x800;
    } else if ((b & 0xf8) == 0xf0) {
        len = 4, cp = b & 0x07u, min = 0x10000;
    } else {
        return 0;
    }
    if (i + len > s.size())
        return 0;
    for (std::size_t k = 1; k < len; ++k) {
        const auto c = static_cast<unsigned char>(s[i + k]);
        if ((c & 0xc0) != 0x80)
            return 0;
        cp = (cp << 6) | (c & 0x3fu);
    }
    if (cp < min || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff))
        return 0;
    codePoint = cp;
    return len;
}

std::string escapeControls(std::string_view s, std::string_view keep)
{
    std::string out;
    out.reserve(s.size());
    auto hex = [&out](std::string_view bytes) {
        for (const char ch : bytes) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned>(static_cast<unsigned char>(ch)));
            out += buf;
        }
    };
    for (std::size_t i = 0; i < s.size();) {
        std::uint32_t cp = 0;
        const std::size_t len = utf8Sequence(s, i, cp);
        if (len == 0) {
            hex(s.substr(i, 1));
            ++i;
            continue;
        }
        const bool control = cp < 0x20 || cp == 0x7f || (cp >= 0x80 && cp <= 0x9f);
        if (control && !(len == 1 && keep.find(s[i]) != std::string_view::npos))
            hex(s.substr(i, len));
        else
            out.append(s.substr(i, len));
        i += len;
    }
    return out;
}

void SafeTextBuf::flushLines(bool all)
{
    const std::size_t newline = m_pending.rfind('\n');
    if (m_pending.empty() || (!all && newline == std::string::npos))
        return;
    const std::size_t n = all ? m_pending.size() : newline + 1;
    const std::string safe = escapeControls(std::string_view(m_pending).substr(0, n), "\n\t");
    m_target->sputn(safe.data(), static_cast<std::streamsize>(safe.size()));
    m_pending.erase(0, n);
}

SafeTextBuf::int_type SafeTextBuf::overflow(int_type c)
{
    if (traits_type::eq_int_type(c, traits_type::eof()))
        return traits_type::not_eof(c);
    m_pending.push_back(traits_type::to_char_type(c));
    if (c == '\n')
        flushLines(false);
    return c;
}

std::streamsize SafeTextBuf::xsputn(const char* s, std::streamsize n)
{
    m_pending.append(s, static_cast<std::size_t>(n));
    if (m_pending.find('\n', m_pending.size() - static_cast<std::size_t>(n)) != std::string::npos)
        flushLines(false);
    return n;
}

int SafeTextBuf::sync()
{
    flushLines(true);
    return m_target->pubsync();
}

} // namespace trajfill::cli
