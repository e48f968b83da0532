// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace trajfill {

/// What went wrong, for a user to read. Problems with user data are Errors;
/// programming errors are assertions.
enum class ErrorCode {
    Io, ///< the file could not be opened, read or written
    UnknownFormat, ///< no reader recognises the content
    Truncated, ///< the file ends before the data it announces
    Malformed, ///< the bytes do not follow the format
    Unsupported, ///< valid, but a variant we do not handle
    InvalidArgument, ///< a parameter or request a user gave is wrong
    NotEnoughContext, ///< a fill method lacks valid frames around the gap
    NotEnoughDonors, ///< an inter-marker method lacks usable donor markers
    Refused, ///< a fill method declines for another stated reason
    Cancelled, ///< the user cancelled a long operation
};

struct Error
{
    ErrorCode code = ErrorCode::Malformed;
    std::string message; ///< plain words; readers name the file and where
    std::optional<std::uint64_t> offset; ///< byte offset in the input, where known
    std::optional<std::int64_t> line; ///< 1-based line, for text formats

    /// "message (at byte N)" / "message (line N)".
    std::string describe() const;
};

/// Either a value or an Error. No exception crosses the core API.
template <typename T>
class [[nodiscard]] Result
{
public:
    Result(T value)
        : m_v(std::in_place_index<0>, std::move(value))
    {
    }
    Result(Error error)
        : m_v(std::in_place_index<1>, std::move(error))
    {
    }

    bool ok() const { return m_v.index() == 0; }
    explicit operator bool() const { return ok(); }

    T& value() & { return std::get<0>(m_v); }
    const T& value() const& { return std::get<0>(m_v); }
    T&& value() && { return std::get<0>(std::move(m_v)); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }

    const Error& error() const { return std::get<1>(m_v); }

private:
    std::variant<T, Error> m_v;
};

/// Result for operations that return nothing on success.
struct Ok
{
};
using Status = Result<Ok>;

inline Error makeError(ErrorCode code, std::string message)
{
    Error e;
    e.code = code;
    e.message = std::move(message);
    return e;
}

} // namespace trajfill
