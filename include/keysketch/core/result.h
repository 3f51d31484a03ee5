// Result<T>: a value, or a readable message saying why there is none.
//
// Expected failures (a bad file, a figure that matches no template) come back as a Result; a programmer's error
// (an index out of range, a broken invariant) stops the program with KS_CHECK, in every build. No exception crosses a module boundary.
// Messages name the place and the reason, e.g. "walk/01.json: /joints/3: x is not a finite number".
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "keysketch/core/check.h"

namespace keysketch {

struct Error {
  std::string message;
};

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : value_(std::move(value)) {}              // NOLINT: implicit by design, `return value;` reads well.
  Result(Error error) : error_(std::move(error.message)) {}  // NOLINT

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }

  // The value; asking for it when there is none is a programmer's error, caught in every build.
  const T& value() const& {
    KS_CHECK(ok(), "Result::value() on an error");
    return *value_;
  }
  T& value() & {
    KS_CHECK(ok(), "Result::value() on an error");
    return *value_;
  }
  T&& value() && {
    KS_CHECK(ok(), "Result::value() on an error");
    return std::move(*value_);
  }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

  // The message; empty when ok().
  const std::string& error() const { return error_; }

 private:
  std::optional<T> value_;
  std::string error_;
};

// Result<void> spelled as a type of its own: success, or a message.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error.message)), ok_(false) {}  // NOLINT
  static Status Ok() { return {}; }
  bool ok() const { return ok_; }
  explicit operator bool() const { return ok_; }
  const std::string& error() const { return error_; }

 private:
  std::string error_;
  bool ok_ = true;
};

}  // namespace keysketch
