#include "core/field_reader.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mcb {
namespace {

std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// JSON pointer escaping (RFC 6901): '~' -> "~0", '/' -> "~1".
std::string EscapePointerToken(std::string_view key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

}  // namespace

std::string ClosestMatch(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::size_t d = EditDistance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  return best_d <= limit ? best : std::string();
}

std::string JsonTypeName(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return "null";
    case nlohmann::json::value_t::boolean: return "a boolean (" + j.dump() + ")";
    case nlohmann::json::value_t::string: return "a string (" + ShortDump(j) + ")";
    case nlohmann::json::value_t::array: return "an array";
    case nlohmann::json::value_t::object: return "an object";
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
    case nlohmann::json::value_t::number_float: return "a number (" + j.dump() + ")";
    default: return "an unsupported value";
  }
}

std::string ShortDump(const nlohmann::json& j) {
  std::string s = j.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

FieldReader::FieldReader(const nlohmann::json& object, std::string pointer)
    : object_(object), pointer_(std::move(pointer)) {
  if (!object_.is_object()) {
    error_ = InputError{pointer_.empty() ? "/" : pointer_,
                        "expected an object, got " + JsonTypeName(object_)};
  }
}

std::string FieldReader::PointerOf(std::string_view key) const {
  return pointer_ + "/" + EscapePointerToken(key);
}

void FieldReader::Fail(std::string_view key, std::string message) {
  if (error_) return;
  error_ = InputError{key.empty() ? pointer_ : PointerOf(key), std::move(message)};
}

void FieldReader::FailAt(std::string_view key, std::size_t index, std::string message) {
  if (error_) return;
  error_ = InputError{PointerOf(key) + "/" + std::to_string(index), std::move(message)};
}

const nlohmann::json* FieldReader::Raw(std::string_view key) const {
  if (!object_.is_object()) return nullptr;
  auto it = object_.find(key);
  return it == object_.end() ? nullptr : &*it;
}

const nlohmann::json* FieldReader::Lookup(std::string_view key, bool required) {
  known_.emplace(key);
  if (error_) return nullptr;
  const nlohmann::json* v = Raw(key);
  if (v == nullptr && required) Fail(key, "required field is missing");
  return v;
}

void FieldReader::Double(std::string_view key, double* out, double min, double max,
                         bool required) {
  const nlohmann::json* v = Lookup(key, required);
  if (v == nullptr) return;
  if (!v->is_number()) {
    Fail(key, "expected a number, got " + JsonTypeName(*v));
    return;
  }
  const double d = v->get<double>();
  if (!(d >= min && d <= max)) {  // written so that NaN fails too
    Fail(key, "value " + Num(d) + " is out of range; expected " + Num(min) + " <= value <= " +
                  Num(max));
    return;
  }
  *out = d;
}

void FieldReader::Int(std::string_view key, std::int64_t* out, std::int64_t min, std::int64_t max,
                      bool required) {
  const nlohmann::json* v = Lookup(key, required);
  if (v == nullptr) return;
  std::int64_t i = 0;
  if (v->is_number_integer()) {
    if (v->is_number_unsigned() &&
        v->get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
      Fail(key, "value " + v->dump() + " is out of range; expected " + std::to_string(min) +
                    " <= value <= " + std::to_string(max));
      return;
    }
    i = v->get<std::int64_t>();
  } else if (v->is_number_float() && std::isfinite(v->get<double>()) &&
             v->get<double>() == std::floor(v->get<double>()) &&
             std::fabs(v->get<double>()) < 9.0e15) {
    i = static_cast<std::int64_t>(v->get<double>());  // 1000.0 is accepted as 1000
  } else {
    Fail(key, "expected an integer, got " + JsonTypeName(*v));
    return;
  }
  if (i < min || i > max) {
    Fail(key, "value " + std::to_string(i) + " is out of range; expected " + std::to_string(min) +
                  " <= value <= " + std::to_string(max));
    return;
  }
  *out = i;
}

void FieldReader::Int(std::string_view key, int* out, int min, int max, bool required) {
  std::int64_t v = *out;
  Int(key, &v, min, max, required);
  *out = static_cast<int>(v);
}

void FieldReader::Bool(std::string_view key, bool* out, bool required) {
  const nlohmann::json* v = Lookup(key, required);
  if (v == nullptr) return;
  if (!v->is_boolean()) {
    Fail(key, "expected true or false, got " + JsonTypeName(*v));
    return;
  }
  *out = v->get<bool>();
}

void FieldReader::String(std::string_view key, std::string* out, bool required) {
  const nlohmann::json* v = Lookup(key, required);
  if (v == nullptr) return;
  if (!v->is_string()) {
    Fail(key, "expected a string, got " + JsonTypeName(*v));
    return;
  }
  *out = v->get<std::string>();
}

void FieldReader::StringList(std::string_view key, std::vector<std::string>* out, bool required) {
  const nlohmann::json* v = Lookup(key, required);
  if (v == nullptr) return;
  if (!v->is_array()) {
    Fail(key, "expected an array of strings, got " + JsonTypeName(*v));
    return;
  }
  std::vector<std::string> items;
  for (std::size_t i = 0; i < v->size(); ++i) {
    const auto& e = (*v)[i];
    if (!e.is_string()) {
      error_ = InputError{PointerOf(key) + "/" + std::to_string(i),
                          "expected a string, got " + JsonTypeName(e)};
      return;
    }
    items.push_back(e.get<std::string>());
  }
  *out = std::move(items);
}

void FieldReader::DoubleList(std::string_view key, std::vector<double>* out, std::size_t size,
                             double min, double max, bool required) {
  const nlohmann::json* v = Lookup(key, required);
  if (v == nullptr) return;
  if (!v->is_array() || (size != 0 && v->size() != size)) {
    Fail(key, "expected an array of " + (size ? std::to_string(size) + " " : std::string()) +
                  "numbers, got " + (v->is_array() ? "an array of " + std::to_string(v->size())
                                                   : JsonTypeName(*v)));
    return;
  }
  std::vector<double> items;
  for (std::size_t i = 0; i < v->size(); ++i) {
    const auto& e = (*v)[i];
    const std::string where = PointerOf(key) + "/" + std::to_string(i);
    if (!e.is_number()) {
      error_ = InputError{where, "expected a number, got " + JsonTypeName(e)};
      return;
    }
    const double d = e.get<double>();
    if (!(d >= min && d <= max)) {
      error_ = InputError{where, "value " + Num(d) + " is out of range; expected " + Num(min) +
                                     " <= value <= " + Num(max)};
      return;
    }
    items.push_back(d);
  }
  *out = std::move(items);
}

void FieldReader::Object(std::string_view key, const std::function<void(FieldReader&)>& read,
                         bool required) {
  const nlohmann::json* v = Lookup(key, required);
  if (v == nullptr) return;
  FieldReader sub(*v, PointerOf(key));
  if (!sub.failed()) read(sub);
  if (auto err = sub.Finish(); err && !error_) error_ = std::move(err);
}

std::optional<InputError> FieldReader::Finish() {
  if (error_) return error_;
  if (!object_.is_object()) return std::nullopt;
  std::vector<std::string> known(known_.begin(), known_.end());
  for (const auto& [key, value] : object_.items()) {
    if (known_.count(key)) continue;
    std::string msg = "unknown field \"" + key + "\"";
    if (auto near = ClosestMatch(key, known); !near.empty()) msg += " (did you mean \"" + near + "\"?)";
    std::string allowed;
    for (const auto& k : known) allowed += (allowed.empty() ? "" : ", ") + k;
    if (!allowed.empty()) msg += "; known fields here: " + allowed;
    return InputError{PointerOf(key), msg};
  }
  return std::nullopt;
}

}  // namespace mcb
