// SPDX-License-Identifier: GPL-3.0-or-later
// Text the CLI prints comes partly from the files it reads (labels, descriptions, events, file names): a
// label holding ESC [ ... would drive the user's terminal. Everything printed goes through SafeTextBuf, which
// shows control characters as \xNN.
#pragma once

#include <cstdint>
#include <ostream>
#include <streambuf>
#include <string>
#include <string_view>

namespace trajfill::cli {

/// Length of the well-formed UTF-8 sequence at s[i] (shortest form, no surrogates, at most U+10FFFF) and its
/// code point; 0 if the byte there does not start one.
std::size_t utf8Sequence(std::string_view s, std::size_t i, std::uint32_t& codePoint);

/// `s` with every control character (C0 but `keep`, DEL, C1) and every byte that is not part of well-formed
/// UTF-8 shown as \xNN (its bytes); printable UTF-8 unchanged.
std::string escapeControls(std::string_view s, std::string_view keep = {});

/// A stream buffer that forwards to another one with escapeControls(..., "\n\t") applied, line by line.
class SafeTextBuf : public std::streambuf
{
public:
    explicit SafeTextBuf(std::streambuf* target)
        : m_target(target)
    {
    }
    ~SafeTextBuf() override { sync(); }

protected:
    int_type overflow(int_type c) override;
    std::streamsize xsputn(const char* s, std::streamsize n) override;
    int sync() override;

private:
    void flushLines(bool all);

    std::streambuf* m_target;
    std::string m_pending;
};

} // namespace trajfill::cli
