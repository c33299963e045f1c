// Errors a user can cause (a bad file, a bad setting, a vanished device) travel as values, not exceptions:
// a Result<T> holds either the value or an Error whose message is one line naming the file and the problem,
// ready to print as is. Broken invariants inside urushi are assertions, not Errors.
#pragma once

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace urushi {

struct Error {
  std::string message;  // one line: "<file>: <problem>"
};

// "path: problem", the one shape every user-facing error takes.
inline Error error_at(const std::string& where, const std::string& problem) {
  return Error{where.empty() ? problem : where + ": " + problem};
}

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : state_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Result(Error error) : state_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return state_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & {
    assert(ok());
    return std::get<0>(state_);
  }
  const T& value() const& {
    assert(ok());
    return std::get<0>(state_);
  }
  T&& value() && {
    assert(ok());
    return std::get<0>(std::move(state_));
  }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const {
    assert(!ok());
    return std::get<1>(state_);
  }

 private:
  std::variant<T, Error> state_;
};

// Result of an operation with no value.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error)), failed_(true) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return !failed_; }
  explicit operator bool() const { return ok(); }
  const Error& error() const {
    assert(failed_);
    return error_;
  }

 private:
  Error error_;
  bool failed_ = false;
};

}  // namespace urushi
