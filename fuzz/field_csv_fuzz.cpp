// The field CSV reader on arbitrary text. A mistake must be a FieldError, nothing else; and a
// field that loads, written back as CSV, must load again to the same plants and layout.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>

#include "engrais/sim/field.hpp"

using namespace engrais::sim;

namespace {

bool same(const Field& a, const Field& b) {
  if (a.plants.size() != b.plants.size()) return false;
  for (std::size_t i = 0; i < a.plants.size(); ++i) {
    const Plant& p = a.plants[i];
    const Plant& q = b.plants[i];
    if (p.x != q.x || p.y != q.y || p.kind != q.kind || p.radius != q.radius) return false;
  }
  const FieldLayout& l = a.layout;
  const FieldLayout& m = b.layout;
  return l.row_spacing == m.row_spacing && l.first_row_y == m.first_row_y &&
         l.row_count == m.row_count && l.crop_x_min == m.crop_x_min && l.crop_x_max == m.crop_x_max;
}

const std::filesystem::path& scratch() {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("engrais_field_fuzz_" + std::to_string(getpid()) + ".csv");
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  Field first;
  try {
    first = parse_field_csv(in, "fuzz.csv");
  } catch (const FieldError&) {
    return 0;
  }
  write_field_csv(first, scratch());
  Field second;
  try {
    second = load_field_csv(scratch());
  } catch (const FieldError& e) {
    std::fprintf(stderr, "the written field does not load: %s\n", e.what());
    std::abort();
  }
  if (!same(first, second)) {
    std::fprintf(stderr, "the written field differs from the one read\n");
    std::abort();
  }
  return 0;
}
