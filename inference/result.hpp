#pragma once
// Bad input is a value, not a crash: every fallible operation on outside data returns a
// Result<T> whose error names where the fault is (file and JSON pointer, or a column).
#include <string>
#include <utility>
#include <variant>

namespace situate {

struct Error {
  std::string source;   // file name, or "" when not from a file
  std::string pointer;  // JSON pointer ("/items/3/category"), or "" when not from JSON
  std::string message;  // what is wrong, in plain words

  // "FILE: at /pointer: message", on one line.
  std::string str() const {
    std::string out;
    if (!source.empty()) out += source + ": ";
    if (!pointer.empty()) out += "at " + pointer + ": ";
    out += message;
    return out;
  }
};

template <class T>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}      // NOLINT: implicit on purpose
  Result(Error error) : v_(std::move(error)) {}  // NOLINT: implicit on purpose

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() & { return std::get<0>(v_); }
  const T& value() const& { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  const Error& error() const { return std::get<1>(v_); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

 private:
  std::variant<T, Error> v_;
};

}  // namespace situate
