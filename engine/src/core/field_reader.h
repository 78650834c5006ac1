#pragma once
// Reads one JSON object of a spec into typed fields, with the error contract of DESIGN.md:
// the first bad field wins and its error names the JSON pointer, the value it got and the rule
// (wrong type, out of range, unknown enum value, unknown field with a "did you mean").
//
// Private to the engine (it exposes nlohmann::json). Usage:
//   FieldReader r(j, "/filter");
//   r.Int("particles", &cfg.particles, 1, kMaxParticles);
//   r.Enum("resampling", &cfg.resampling, {{"systematic", Resampling::kSystematic}, ...});
//   r.Object("init", [&](FieldReader& init) { init.String("type", &cfg.init_type); });
//   if (auto err = r.Finish()) return *err;   // also rejects fields nobody read
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mcb/core/input_error.h"

namespace mcb {

// The closest of `candidates` to `word` by edit distance, or "" when none is close.
std::string ClosestMatch(std::string_view word, const std::vector<std::string>& candidates);
// JSON type name for messages: "a string", "a number", "an object", ...
std::string JsonTypeName(const nlohmann::json& j);
// A JSON value shortened for messages.
std::string ShortDump(const nlohmann::json& j);

class FieldReader {
 public:
  // `pointer` is the JSON pointer of `object` in the whole spec ("" for the root).
  FieldReader(const nlohmann::json& object, std::string pointer);

  // Each reader leaves *out untouched when the key is absent (defaults stay) unless `required`.
  // Bounds are inclusive; a NaN or infinite number is rejected.
  void Double(std::string_view key, double* out, double min, double max, bool required = false);
  void Int(std::string_view key, std::int64_t* out, std::int64_t min, std::int64_t max,
           bool required = false);
  void Int(std::string_view key, int* out, int min, int max, bool required = false);
  void Bool(std::string_view key, bool* out, bool required = false);
  void String(std::string_view key, std::string* out, bool required = false);
  void StringList(std::string_view key, std::vector<std::string>* out, bool required = false);
  void DoubleList(std::string_view key, std::vector<double>* out, std::size_t size, double min,
                  double max, bool required = false);
  template <class E>
  void Enum(std::string_view key, E* out, std::initializer_list<std::pair<const char*, E>> options,
            bool required = false);
  // Calls `read` with a reader for the nested object (absent: not called, unless required).
  void Object(std::string_view key, const std::function<void(FieldReader&)>& read,
              bool required = false);
  // Marks a key as handled elsewhere, so Finish() does not call it unknown.
  void Accept(std::string_view key) { known_.emplace(key); }

  bool Has(std::string_view key) const { return object_.is_object() && object_.contains(key); }
  const nlohmann::json* Raw(std::string_view key) const;
  std::string PointerOf(std::string_view key) const;

  // Records an error found by the caller (first error wins).
  void Fail(std::string_view key, std::string message);
  // The same for element `index` of the array `key` (pointer ".../key/index").
  void FailAt(std::string_view key, std::size_t index, std::string message);
  bool failed() const { return error_.has_value(); }

  // The first error, or an "unknown field" error for a key nobody read.
  [[nodiscard]] std::optional<InputError> Finish();

 private:
  const nlohmann::json* Lookup(std::string_view key, bool required);

  const nlohmann::json& object_;
  std::string pointer_;
  std::set<std::string, std::less<>> known_;
  std::optional<InputError> error_;
};

template <class E>
void FieldReader::Enum(std::string_view key, E* out,
                       std::initializer_list<std::pair<const char*, E>> options, bool required) {
  const nlohmann::json* v = Lookup(key, required);
  if (v == nullptr) return;
  std::vector<std::string> names;
  for (const auto& [name, value] : options) names.emplace_back(name);
  std::string expected;
  for (const auto& n : names) expected += (expected.empty() ? "\"" : ", \"") + n + "\"";
  if (!v->is_string()) {
    Fail(key, "expected one of " + expected + ", got " + JsonTypeName(*v));
    return;
  }
  const auto& s = v->get_ref<const std::string&>();
  for (const auto& [name, value] : options) {
    if (s == name) {
      *out = value;
      return;
    }
  }
  std::string msg = "unknown value \"" + s + "\"; expected one of " + expected;
  if (auto near = ClosestMatch(s, names); !near.empty()) msg += " (did you mean \"" + near + "\"?)";
  Fail(key, msg);
}

}  // namespace mcb
