#pragma once
// A numeric CSV table read whole: a header row of names, then rows of numbers. Empty cells are
// kept as NaN and allowed only where the caller says so. Every error names the file, the line
// and the column: `training1.csv:17: column 'range' is not a number: "abc"`.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "mcb/core/input_error.h"

namespace mcb {

class CsvTable {
 public:
  // Reads and parses a file; `display_name` is what errors call it (e.g. "training1.csv").
  static Expected<CsvTable> Read(const std::filesystem::path& file, std::string display_name);
  // Parses text already in memory (tests, HTTP uploads).
  static Expected<CsvTable> Parse(std::string_view text, std::string display_name);

  std::size_t rows() const { return line_of_row_.size(); }
  const std::vector<std::string>& header() const { return header_; }
  bool HasColumn(std::string_view name) const { return Find(name) >= 0; }

  // The column `name`; fails when it is missing, or when it has an empty cell and
  // `allow_empty` is false. Empty cells read as NaN.
  Expected<std::vector<double>> Column(std::string_view name, bool allow_empty = false) const;

  // 1-based line in the file of data row `row` (the header is line 1).
  std::size_t LineOf(std::size_t row) const { return line_of_row_[row]; }
  // "name:line: " for messages about a row found bad after parsing.
  std::string At(std::size_t row) const;
  const std::string& name() const { return name_; }

 private:
  int Find(std::string_view name) const;

  std::string name_;
  std::vector<std::string> header_;
  std::vector<std::vector<double>> columns_;
  std::vector<std::size_t> first_empty_row_;  // per column; rows() when none
  std::vector<std::size_t> line_of_row_;
};

}  // namespace mcb
