#include "mcb/core/csv_table.h"

#include <charconv>
#include <cmath>
#include <limits>

#include "mcb/core/file_read.h"

namespace mcb {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

void SplitFields(std::string_view line, std::vector<std::string_view>* out) {
  out->clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      out->push_back(Trim(line.substr(start)));
      return;
    }
    out->push_back(Trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

std::string Quote(std::string_view s) {
  constexpr std::size_t kMax = 40;
  std::string q = "\"";
  q += s.size() > kMax ? std::string(s.substr(0, kMax)) + "..." : std::string(s);
  return q + "\"";
}

}  // namespace

Expected<CsvTable> CsvTable::Read(const std::filesystem::path& file, std::string display_name) {
  auto text = ReadFileBytes(file, display_name);
  if (!text) return text.error();
  return Parse(*text, std::move(display_name));
}

Expected<CsvTable> CsvTable::Parse(std::string_view text, std::string display_name) {
  CsvTable t;
  t.name_ = std::move(display_name);
  auto error = [&](std::size_t line, const std::string& msg) {
    return InputError{t.name_ + ":" + std::to_string(line), msg, "bad_data"};
  };
  std::vector<std::string_view> fields;
  std::size_t line_no = 0;
  std::size_t pos = 0;
  bool have_header = false;
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    const std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    if (Trim(line).empty()) continue;
    SplitFields(line, &fields);
    if (!have_header) {
      for (auto f : fields) t.header_.emplace_back(f);
      t.columns_.resize(t.header_.size());
      t.first_empty_row_.assign(t.header_.size(), std::numeric_limits<std::size_t>::max());
      have_header = true;
      continue;
    }
    if (fields.size() != t.header_.size()) {
      return error(line_no, "expected " + std::to_string(t.header_.size()) + " fields (as in the "
                            "header), got " + std::to_string(fields.size()));
    }
    const std::size_t row = t.line_of_row_.size();
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const std::string_view f = fields[c];
      double v = std::numeric_limits<double>::quiet_NaN();
      if (f.empty()) {
        if (t.first_empty_row_[c] == std::numeric_limits<std::size_t>::max())
          t.first_empty_row_[c] = row;
      } else {
        const char* first = f.data();
        if (*first == '+') ++first;
        const auto [end, ec] = std::from_chars(first, f.data() + f.size(), v);
        if (ec != std::errc() || end != f.data() + f.size())
          return error(line_no, "column '" + t.header_[c] + "' is not a number: " + Quote(f));
        if (!std::isfinite(v))
          return error(line_no, "column '" + t.header_[c] + "' is not finite: " + Quote(f));
      }
      t.columns_[c].push_back(v);
    }
    t.line_of_row_.push_back(line_no);
  }
  if (!have_header) return InputError{t.name_, "file is empty; expected a header row", "bad_data"};
  if (t.line_of_row_.empty())
    return InputError{t.name_, "file has a header but no data rows", "bad_data"};
  return t;
}

int CsvTable::Find(std::string_view name) const {
  for (std::size_t c = 0; c < header_.size(); ++c)
    if (header_[c] == name) return static_cast<int>(c);
  return -1;
}

Expected<std::vector<double>> CsvTable::Column(std::string_view name, bool allow_empty) const {
  const int c = Find(name);
  if (c < 0) {
    std::string have;
    for (const auto& h : header_) have += (have.empty() ? "'" : ", '") + h + "'";
    return InputError{name_ + ":1", "missing column '" + std::string(name) + "' (header has " +
                                        have + ")", "bad_data"};
  }
  const std::size_t empty_row = first_empty_row_[static_cast<std::size_t>(c)];
  if (!allow_empty && empty_row < rows()) {
    return InputError{name_ + ":" + std::to_string(LineOf(empty_row)),
                      "column '" + std::string(name) + "' is empty", "bad_data"};
  }
  return columns_[static_cast<std::size_t>(c)];
}

std::string CsvTable::At(std::size_t row) const {
  return name_ + ":" + std::to_string(LineOf(row)) + ": ";
}

}  // namespace mcb
