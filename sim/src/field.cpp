#include "engrais/sim/field.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include "csv_text.hpp"

namespace engrais::sim {
namespace {

using detail::split_commas;
using detail::trim;

[[noreturn]] void fail(const std::string& source, std::size_t line, const std::string& what) {
  throw FieldError(source + ":" + std::to_string(line) + ": " + what);
}

double parse_number(std::string_view text, const std::string& column, const std::string& source,
                    std::size_t line) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc{} || ptr != end || !std::isfinite(value)) {
    fail(source, line, "column '" + column + "': '" + std::string(text) + "' is not a number");
  }
  return value;
}

double median(std::vector<double> v) {
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)));
}

void fill_crop_extent(const std::vector<Plant>& plants, FieldLayout& layout) {
  bool first = true;
  for (const Plant& p : plants) {
    if (p.kind != PlantKind::crop) continue;
    layout.crop_x_min = first ? p.x : std::min(layout.crop_x_min, p.x);
    layout.crop_x_max = first ? p.x : std::max(layout.crop_x_max, p.x);
    first = false;
  }
}

}  // namespace

std::size_t Field::crop_count() const {
  return static_cast<std::size_t>(std::count_if(
      plants.begin(), plants.end(), [](const Plant& p) { return p.kind == PlantKind::crop; }));
}

std::size_t Field::weed_count() const {
  return plants.size() - crop_count();
}

FieldLayout derive_layout(const std::vector<Plant>& plants, const std::string& source) {
  std::vector<double> ys;
  for (const Plant& p : plants) {
    if (p.kind == PlantKind::crop) ys.push_back(p.y);
  }
  if (ys.empty()) throw FieldError(source + ": no crops to derive the row layout from");
  std::sort(ys.begin(), ys.end());
  double widest = 0.0;
  for (std::size_t i = 1; i < ys.size(); ++i) widest = std::max(widest, ys[i] - ys[i - 1]);
  if (widest < 0.2) throw FieldError(source + ": the crops form a single row; cannot derive D");

  std::vector<double> medians;
  std::vector<double> cluster{ys.front()};
  for (std::size_t i = 1; i <= ys.size(); ++i) {
    if (i == ys.size() || ys[i] - ys[i - 1] > 0.5 * widest) {
      medians.push_back(median(cluster));
      cluster.clear();
    }
    if (i < ys.size()) cluster.push_back(ys[i]);
  }

  std::vector<double> steps;
  for (std::size_t i = 1; i < medians.size(); ++i) steps.push_back(medians[i] - medians[i - 1]);
  const double rough = median(steps);
  // Indices from the rough spacing keep a row missing across the whole field from shifting the
  // ones after it.
  std::vector<double> index;
  for (double m : medians) index.push_back(std::round((m - medians.front()) / rough));
  const double n = static_cast<double>(medians.size());
  double ki = 0.0, mi = 0.0;
  for (std::size_t i = 0; i < medians.size(); ++i) {
    ki += index[i] / n;
    mi += medians[i] / n;
  }
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < medians.size(); ++i) {
    sxy += (index[i] - ki) * (medians[i] - mi);
    sxx += (index[i] - ki) * (index[i] - ki);
  }
  FieldLayout layout;
  layout.row_spacing = sxy / sxx;
  layout.first_row_y = mi - layout.row_spacing * ki;
  layout.row_count = static_cast<int>(index.back()) + 1;
  fill_crop_extent(plants, layout);
  return layout;
}

std::optional<FieldLayout> paper_field_layout(std::string_view name) {
  static constexpr std::array<std::pair<std::string_view, double>, 4> kPaper{
      {{"engrais1", 1.5}, {"engrais2", 1.0}, {"engrais3", 1.3}, {"engrais4", 1.0}}};
  for (const auto& [paper_name, spacing] : kPaper) {
    if (name == paper_name) {
      FieldLayout layout;
      layout.row_spacing = spacing;
      layout.first_row_y = -spacing / 2.0;
      layout.row_count = 6;
      return layout;
    }
  }
  return std::nullopt;
}

Field parse_field_csv(std::istream& in, const std::string& source,
                      std::optional<FieldLayout> layout) {
  std::string line;
  std::size_t line_no = 0;
  if (!std::getline(in, line)) fail(source, 1, "empty file (expected header x,y,kind,radius)");
  ++line_no;
  const auto header = split_commas(detail::strip_utf8_bom(line));
  constexpr std::array<std::string_view, 4> kColumns{"x", "y", "kind", "radius"};
  std::array<std::size_t, 4> column_at{};
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    const auto it = std::find(header.begin(), header.end(), kColumns[c]);
    if (it == header.end()) {
      fail(source, line_no, "missing column '" + std::string(kColumns[c]) + "' in header");
    }
    column_at[c] = static_cast<std::size_t>(it - header.begin());
  }

  Field field;
  field.source = source;
  field.name = std::filesystem::path(source).stem().string();
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    const auto cells = split_commas(line);
    if (cells.size() != header.size()) {
      fail(source, line_no,
           "expected " + std::to_string(header.size()) + " fields, got " +
               std::to_string(cells.size()));
    }
    Plant p;
    p.x = parse_number(cells[column_at[0]], "x", source, line_no);
    p.y = parse_number(cells[column_at[1]], "y", source, line_no);
    const std::string_view kind = cells[column_at[2]];
    if (kind == "crop") {
      p.kind = PlantKind::crop;
    } else if (kind == "weed") {
      p.kind = PlantKind::weed;
    } else {
      fail(source, line_no, "unknown kind '" + std::string(kind) + "' (expected crop or weed)");
    }
    p.radius = parse_number(cells[column_at[3]], "radius", source, line_no);
    if (p.radius <= 0.0) fail(source, line_no, "radius must be positive");
    field.plants.push_back(p);
  }
  if (field.crop_count() == 0) fail(source, line_no, "no crop in the file");
  if (layout) {
    field.layout = *layout;
    fill_crop_extent(field.plants, field.layout);
  } else {
    try {
      field.layout = derive_layout(field.plants, source);
    } catch (const FieldError& e) {
      fail(source, line_no, e.what());
    }
  }
  return field;
}

Field load_field_csv(const std::filesystem::path& path, std::optional<FieldLayout> layout) {
  std::ifstream in(path);
  if (!in) throw FieldError(path.string() + ":0: cannot open field file");
  return parse_field_csv(in, path.string(), layout);
}

std::filesystem::path resolve_field_path(std::string_view name_or_path,
                                         const std::filesystem::path& fields_dir) {
  if (paper_field_layout(name_or_path)) {
    const auto path = fields_dir / (std::string(name_or_path) + ".csv");
    if (std::filesystem::is_regular_file(path)) return path;
    throw FieldError(path.string() + ":0: paper field '" + std::string(name_or_path) +
                     "' not found");
  }
  const std::filesystem::path path(name_or_path);
  if (std::filesystem::is_regular_file(path)) return path;
  throw FieldError(std::string(name_or_path) +
                   ":0: neither a field name (engrais1..engrais4) nor a readable file");
}

Field load_field(std::string_view name_or_path, const std::filesystem::path& fields_dir) {
  if (is_generated_field_spec(name_or_path)) return generated_field(name_or_path);
  const auto path = resolve_field_path(name_or_path, fields_dir);
  return load_field_csv(path, paper_field_layout(path.stem().string()));
}

void write_field_csv(const Field& field, const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw FieldError(path.string() + ":0: cannot write field file");
  out << "x,y,kind,radius\n" << std::setprecision(17);
  for (const Plant& p : field.plants) {
    out << p.x << ',' << p.y << ',' << (p.kind == PlantKind::crop ? "crop" : "weed") << ','
        << p.radius << '\n';
  }
  if (!out) throw FieldError(path.string() + ":0: write failed");
}

}  // namespace engrais::sim
