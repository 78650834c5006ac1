#include "core/json_locate.h"

#include <algorithm>
#include <vector>

#include "mcb/core/printable.h"

namespace mcb {
namespace {

using nlohmann::json;

// A SAX consumer that only keeps the path to the value being read (RFC 6901 pointer tokens).
class PathTracker {
 public:
  bool null() { return Value(); }
  bool boolean(bool) { return Value(); }
  bool number_integer(json::number_integer_t) { return Value(); }
  bool number_unsigned(json::number_unsigned_t) { return Value(); }
  bool number_float(json::number_float_t, const json::string_t&) { return Value(); }
  bool string(json::string_t&) { return Value(); }
  bool binary(json::binary_t&) { return Value(); }
  bool start_object(std::size_t) { return Open(false); }
  bool start_array(std::size_t) { return Open(true); }
  bool end_object() { return Close(); }
  bool end_array() { return Close(); }
  bool key(json::string_t& k) {
    if (!frames_.empty()) {
      frames_.back().key = k;
      frames_.back().has_key = true;
    }
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) {
    return false;
  }

  std::string Pointer() const {
    std::string p;
    for (const Frame& f : frames_) {
      if (f.array) {
        p += '/';
        p += std::to_string(f.index);
      } else if (f.has_key) {
        std::string token;
        for (char c : f.key) token += c == '~' ? std::string("~0") : c == '/' ? std::string("~1") : std::string(1, c);
        p += '/';
        p += token;
      }
    }
    return p;
  }

 private:
  struct Frame {
    bool array = false;
    bool has_key = false;
    std::size_t index = 0;
    std::string key;
  };
  bool Value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }
  bool Open(bool array) {
    frames_.push_back(Frame{array, false, 0, {}});
    return true;
  }
  bool Close() {
    if (!frames_.empty()) frames_.pop_back();
    return Value();
  }
  std::vector<Frame> frames_;
};

// nlohmann reports the byte offset of a syntax error; users want line and column.
InputError SyntaxError(std::string_view text, const json::parse_error& e) {
  std::size_t line = 1, column = 1;
  const std::size_t end = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
  for (std::size_t i = 0; i < end; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  std::string what = e.what();
  // "[json.exception.parse_error.101] parse error at line 1, column 5: syntax error ..." -> tail
  if (auto pos = what.find("syntax error"); pos != std::string::npos) what = what.substr(pos);
  return InputError{"line " + std::to_string(line) + ", column " + std::to_string(column),
                    "malformed JSON: " + Printable(what), "malformed_json"};
}

}  // namespace

std::string PointerOfParseFailure(std::string_view text) {
  PathTracker tracker;
  const bool ok = json::sax_parse(text, &tracker);
  return ok ? std::string() : tracker.Pointer();
}

Expected<json> ParseUserJson(std::string_view text) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    return SyntaxError(text, e);
  } catch (const json::out_of_range& e) {
    // 406: "number overflow parsing '1e309'" (the value is finite in no C++ type we read).
    std::string what = e.what();
    if (auto pos = what.find("] "); pos != std::string::npos) what = what.substr(pos + 2);
    return InputError{PointerOfParseFailure(text),
                      Printable(what) + "; numbers must be within the range of a double (|x| < 1.8e308)"};
  } catch (const json::exception& e) {
    return InputError{PointerOfParseFailure(text), "cannot read the JSON: " + Printable(e.what())};
  }
}

}  // namespace mcb
