#pragma once
// Errors in user input (specs, CSV files, HTTP bodies). Bad input never throws and never
// aborts: functions that read it return Expected<T>. Bugs (broken invariants) use MCB_ASSERT.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <variant>

namespace mcb {

struct InputError {
  std::string where;    // JSON pointer ("/filter/particles") or "file:line"
  std::string message;  // names the value it got and the rule it broke
  std::string code = "invalid_spec";  // machine-readable kind, e.g. invalid_spec, bad_data
};

// "where: message", the one-line form the CLI prints.
std::string Describe(const InputError& e);

// A number as %g, e.g. Num(1e-9) == "1e-09" (std::to_string gives "0.000000").
std::string Num(double v);

// Either a value or the InputError that prevented it (C++23's std::expected, minimal).
template <class T>
class Expected {
 public:
  Expected(T value) : v_(std::move(value)) {}             // NOLINT: implicit by design
  Expected(InputError error) : v_(std::move(error)) {}    // NOLINT: implicit by design
  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() { return std::get<0>(v_); }
  const T& value() const { return std::get<0>(v_); }
  T& operator*() { return value(); }
  const T& operator*() const { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  const InputError& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, InputError> v_;
};

[[noreturn]] void AssertFailed(const char* expr, const char* file, int line, const char* msg);

}  // namespace mcb

// Aborts with a message on a broken invariant (a bug, never bad input).
#define MCB_ASSERT(cond, msg) \
  ((cond) ? static_cast<void>(0) : ::mcb::AssertFailed(#cond, __FILE__, __LINE__, (msg)))
