// Text helpers shared by the report writers of engrais-bench (paper grid and stress suite).
#pragma once

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace engrais::experiments::report_text {

inline std::string fmt(const char* format, double v) {
  char text[64];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

// Three significant digits, "n/a" for NaN.
inline std::string sig(double v) {
  return std::isfinite(v) ? fmt("%.3g", v) : std::string("n/a");
}

inline std::string percent(double fraction) {
  return fmt("%.0f", fraction * 100.0) + " %";
}

inline std::string csv_number(double v) {
  return std::isfinite(v) ? fmt("%.9g", v) : std::string();
}

// Every digit a double needs to read back the same: a start pose written so that
// `engrais-sim --start X,Y,YAW` repeats the run bit for bit (nine digits start another run,
// and a closed loop on a field soon parts from it).
inline std::string csv_exact(double v) {
  return std::isfinite(v) ? fmt("%.17g", v) : std::string();
}

inline std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return q + "\"";
}

inline std::string md_text(std::string s) {
  for (auto& c : s)
    if (c == '|' || c == '\n') c = ' ';
  return s;
}

inline void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

}  // namespace engrais::experiments::report_text
