// Result<T>: the value of an operation that can fail at run time for reasons a person can act on
// (a missing file, a malformed scene, a shader that does not compile, no Vulkan device).
// Programming errors are not Results: they abort with a message (see CS_CHECK in core/check.h).
#pragma once

#include <string>
#include <utility>
#include <variant>

namespace cs {

// An error meant for a person: `message` names the thing (file, flag, parameter) and what is
// wrong with it, e.g. "scene.json:12: key 'sun.irradiance' must be an array of 3 numbers".
struct Error {
    std::string message;
};

template <typename T>
class [[nodiscard]] Result {
public:
    Result(T value) : state_(std::move(value)) {}
    Result(Error error) : state_(std::move(error)) {}

    bool ok() const { return std::holds_alternative<T>(state_); }
    explicit operator bool() const { return ok(); }

    T& value() & { return std::get<T>(state_); }
    const T& value() const& { return std::get<T>(state_); }
    T&& value() && { return std::get<T>(std::move(state_)); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    T& operator*() & { return value(); }

    const Error& error() const { return std::get<Error>(state_); }

private:
    std::variant<T, Error> state_;
};

// Result<void>: success or an Error.
struct Ok {};
using Status = Result<Ok>;
inline Status ok_status() { return Ok{}; }

inline Error make_error(std::string message) { return Error{std::move(message)}; }

}  // namespace cs
