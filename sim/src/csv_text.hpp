// Small text helpers shared by the CSV readers of the simulator (fields, scripted commands).
#pragma once

#include <string_view>
#include <vector>

namespace engrais::sim::detail {

// Strips spaces, tabs and a Windows line end.
inline std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

// Spreadsheets on Windows save "CSV UTF-8" with a byte-order mark before the header; without this
// the first column would be named "\xEF\xBB\xBFx".
inline std::string_view strip_utf8_bom(std::string_view s) {
  if (s.substr(0, 3) == "\xEF\xBB\xBF") s.remove_prefix(3);
  return s;
}

// Cells of one CSV line (no quoting: the simulator's files hold numbers and plain words).
inline std::vector<std::string_view> split_commas(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace engrais::sim::detail
