#include "engrais/sim/field.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>

#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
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

// A crop's row id is an integer; a weed belongs to no row and leaves the cell empty.
int parse_row_id(std::string_view text, PlantKind kind, const std::string& source,
                 std::size_t line) {
  if (kind == PlantKind::weed) {
    if (!text.empty()) fail(source, line, "column 'row': a weed has no row (leave it empty)");
    return -1;
  }
  int id = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, id);
  if (text.empty() || ec != std::errc{} || ptr != end || id < 0) {
    fail(source, line,
         "column 'row': '" + std::string(text) + "' is not a row id (a non-negative integer)");
  }
  return id;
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

Obstacle parse_obstacle(const std::vector<std::string_view>& cells, ObstacleKind kind, double x,
                        double y, std::size_t radius_at,
                        const std::array<std::optional<std::size_t>, 6>& optional_at,
                        const std::string& source, std::size_t line) {
  static constexpr std::array<const char*, 6> kNames{"length", "width",   "vx",
                                                     "vy",     "t_start", "t_end"};
  std::array<std::optional<double>, 6> value{};
  for (std::size_t c = 0; c < value.size(); ++c) {
    if (!optional_at[c] || cells[*optional_at[c]].empty()) continue;
    value[c] = parse_number(cells[*optional_at[c]], kNames[c], source, line);
  }
  Obstacle o;
  o.kind = kind;
  o.x = x;
  o.y = y;
  o.radius = parse_number(cells[radius_at], "radius", source, line);
  if (o.radius <= 0.0) fail(source, line, "radius must be positive");
  // A box without a size is a cube of the radius's half-side.
  o.length = value[0].value_or(2.0 * o.radius);
  o.width = value[1].value_or(2.0 * o.radius);
  if (kind == ObstacleKind::box && (o.length <= 0.0 || o.width <= 0.0))
    fail(source, line, "a box needs a positive length and width");
  o.vx = value[2].value_or(0.0);
  o.vy = value[3].value_or(0.0);
  if (kind != ObstacleKind::person && (o.vx != 0.0 || o.vy != 0.0))
    fail(source, line,
         "only a person moves (vx, vy must be empty or 0 for a " + std::string(to_string(kind)) +
             ")");
  o.t_start = value[4].value_or(0.0);
  o.t_end = value[5].value_or(0.0);
  if (kind == ObstacleKind::person && (o.vx != 0.0 || o.vy != 0.0) && !(o.t_end > o.t_start))
    fail(source, line, "a walking person needs t_end > t_start");
  return o;
}

}  // namespace

std::size_t Field::crop_count() const {
  return static_cast<std::size_t>(std::count_if(
      plants.begin(), plants.end(), [](const Plant& p) { return p.kind == PlantKind::crop; }));
}

std::size_t Field::weed_count() const {
  return plants.size() - crop_count();
}

namespace {

// Crops split into rows at gaps in `values` (one per crop, sorted order not required) wider than
// half the widest gap; each cluster lists crop indices. Throws when there is no gap of 0.2 m.
std::vector<std::vector<std::size_t>> split_at_gaps(const std::vector<double>& values,
                                                    const std::string& source) {
  std::vector<std::size_t> order(values.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  double widest = 0.0;
  for (std::size_t i = 1; i < order.size(); ++i)
    widest = std::max(widest, values[order[i]] - values[order[i - 1]]);
  if (widest < 0.2) throw FieldError(source + ": the crops form a single row; cannot derive D");
  std::vector<std::vector<std::size_t>> clusters{{order.front()}};
  for (std::size_t i = 1; i < order.size(); ++i) {
    if (values[order[i]] - values[order[i - 1]] > 0.5 * widest) clusters.emplace_back();
    clusters.back().push_back(order[i]);
  }
  return clusters;
}

RowExtent extent_of(const std::vector<geometry::Point2>& crops) {
  RowExtent e{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const auto& p : crops) {
    e.x_first = std::min(e.x_first, p.x);
    e.x_last = std::max(e.x_last, p.x);
  }
  return e;
}

// Lanes between the rows, a lane whose rows have no crop at all spanning the whole field.
void add_lanes(FieldLayout& layout, const std::vector<RowExtent>& extents) {
  try {
    layout.lane_lines = lanes_between(layout.row_lines, extents);
  } catch (const std::invalid_argument& e) {
    throw FieldError(std::string("field layout: ") + e.what());
  }
  for (auto& lane : layout.lane_lines) {
    if (std::isfinite(lane.x_start) && std::isfinite(lane.x_end)) continue;
    lane.x_start = layout.crop_x_min;
    lane.x_end = layout.crop_x_max;
  }
}

// Curved rows: spacing is the median lane width at the lanes' middles, row 0 is taken at the
// first crop.
void summarise_lines(FieldLayout& layout) {
  std::vector<double> widths;
  for (int k = 0; k < layout.lane_count(); ++k) {
    const LaneLine& lane = layout.lane_lines[static_cast<std::size_t>(k)];
    widths.push_back(layout.lane_width(k, 0.5 * (lane.x_start + lane.x_end)));
  }
  layout.row_spacing = widths.empty() ? 1.0 : median(widths);
  layout.first_row_y = layout.row_lines.front().y_at(layout.crop_x_min);
}

// How far the crops lie from their nearest row line: the share within a third of the row spacing
// (rows found at the wrong place leave many crops far from every line) and the RMS distance.
struct RowFit {
  double held = 0.0;
  double rms = 0.0;
  bool holds() const { return held >= 0.9; }
};

RowFit row_fit(const FieldLayout& layout, const std::vector<geometry::Point2>& crops) {
  std::size_t held = 0;
  double sq = 0.0;
  for (const auto& c : crops) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& row : layout.row_lines) nearest = std::min(nearest, row.distance_to(c.x, c.y));
    if (nearest <= layout.row_spacing / 3.0) ++held;
    sq += nearest * nearest;
  }
  const auto n = static_cast<double>(crops.size());
  return {static_cast<double>(held) / n, std::sqrt(sq / n)};
}

FieldLayout straight_layout(const std::vector<geometry::Point2>& crops, const std::string& source) {
  std::vector<double> ys;
  for (const auto& c : crops) ys.push_back(c.y);
  const auto clusters = split_at_gaps(ys, source);
  std::vector<double> medians;
  for (const auto& cluster : clusters) {
    std::vector<double> v;
    for (std::size_t i : cluster) v.push_back(ys[i]);
    medians.push_back(median(v));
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
  const RowExtent all = extent_of(crops);
  layout.crop_x_min = all.x_first;
  layout.crop_x_max = all.x_last;
  std::vector<RowExtent> extents(static_cast<std::size_t>(layout.row_count),
                                 extent_of({}));  // a row with no crop has an empty extent
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    std::vector<geometry::Point2> row;
    for (std::size_t i : clusters[c]) row.push_back(crops[i]);
    extents[static_cast<std::size_t>(index[c])] = extent_of(row);
  }
  for (int k = 0; k < layout.row_count; ++k)
    layout.row_lines.push_back(XCurve::straight(layout.row_y(k), all.x_first, all.x_last));
  add_lanes(layout, extents);
  return layout;
}

FieldLayout layout_from_groups(const std::vector<std::vector<geometry::Point2>>& rows,
                               const std::string& source) {
  if (rows.size() < 2) throw FieldError(source + ": one row of crops; a lane needs two rows");
  std::vector<XCurve> curves;
  std::vector<RowExtent> extents;
  std::vector<geometry::Point2> all;
  for (const auto& row : rows) {
    try {
      curves.push_back(fit_row_curve(row));
    } catch (const std::invalid_argument& e) {
      throw FieldError(std::string("field layout: ") + e.what());
    }
    extents.push_back(extent_of(row));
    all.insert(all.end(), row.begin(), row.end());
  }
  const RowExtent whole = extent_of(all);
  const double x_mid = 0.5 * (whole.x_first + whole.x_last);
  std::vector<std::size_t> order(rows.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return curves[a].y_at(x_mid) < curves[b].y_at(x_mid);
  });
  FieldLayout layout;
  layout.row_count = static_cast<int>(rows.size());
  layout.crop_x_min = whole.x_first;
  layout.crop_x_max = whole.x_last;
  std::vector<RowExtent> sorted_extents;
  for (std::size_t i : order) {
    layout.row_lines.push_back(curves[i]);
    sorted_extents.push_back(extents[i]);
  }
  add_lanes(layout, sorted_extents);
  summarise_lines(layout);
  return layout;
}

// Rows found along the field: the crops minus a least-squares parabola through all of them are
// split at their gaps, so a common bow no longer mixes the rows' y ranges.
FieldLayout bowed_layout(const std::vector<geometry::Point2>& crops, const std::string& source) {
  const RowExtent whole = extent_of(crops);
  const double x_mid = 0.5 * (whole.x_first + whole.x_last);
  const double half = std::max(0.5 * (whole.x_last - whole.x_first), 1e-3);
  Eigen::MatrixXd a(static_cast<Eigen::Index>(crops.size()), 3);
  Eigen::VectorXd b(static_cast<Eigen::Index>(crops.size()));
  for (std::size_t i = 0; i < crops.size(); ++i) {
    const double u = (crops[i].x - x_mid) / half;
    a.row(static_cast<Eigen::Index>(i)) << 1.0, u, u * u;
    b[static_cast<Eigen::Index>(i)] = crops[i].y;
  }
  const Eigen::Vector3d bow = a.colPivHouseholderQr().solve(b);
  std::vector<double> rest;
  for (std::size_t i = 0; i < crops.size(); ++i) {
    const double u = (crops[i].x - x_mid) / half;
    rest.push_back(crops[i].y - (bow[0] + bow[1] * u + bow[2] * u * u));
  }
  std::vector<std::vector<geometry::Point2>> rows;
  for (const auto& cluster : split_at_gaps(rest, source)) {
    rows.emplace_back();
    for (std::size_t i : cluster) rows.back().push_back(crops[i]);
  }
  return layout_from_groups(rows, source);
}

}  // namespace

FieldLayout derive_layout(const std::vector<Plant>& plants, const std::string& source) {
  std::vector<geometry::Point2> crops;
  for (const Plant& p : plants) {
    if (p.kind == PlantKind::crop) crops.push_back({p.x, p.y});
  }
  if (crops.empty()) throw FieldError(source + ": no crops to derive the row layout from");
  std::string straight_failure;
  std::optional<FieldLayout> straight, bowed;
  RowFit straight_fit, bowed_fit;
  try {
    straight = straight_layout(crops, source);
    straight_fit = row_fit(*straight, crops);
    if (!straight_fit.holds()) straight_failure = source + ": the crops lie far from straight rows";
  } catch (const FieldError& e) {
    straight_failure = e.what();
  }
  try {
    bowed = bowed_layout(crops, source);
    bowed_fit = row_fit(*bowed, crops);
  } catch (const FieldError&) {
    // The straight attempt's message says more about such crops.
  }
  const bool bowed_holds = bowed && bowed->row_count >= 2 && bowed_fit.holds();
  if (straight && straight_fit.holds()) {
    // Fitted curves always follow the jitter a little better than straight lines; only a clearly
    // better fit is a bow.
    if (bowed_holds && bowed_fit.rms < 0.7 * straight_fit.rms) return *bowed;
    return *straight;
  }
  if (bowed_holds) return *bowed;
  throw FieldError(straight_failure +
                   " (neither straight rows nor rows along a common bow hold the crops; give each "
                   "crop its row in a 'row' column)");
}

FieldLayout layout_from_rows(const std::vector<Plant>& plants, const std::vector<int>& row_ids,
                             const std::string& source) {
  if (row_ids.size() != plants.size())
    throw FieldError(source + ": " + std::to_string(row_ids.size()) + " row ids for " +
                     std::to_string(plants.size()) + " plants");
  std::map<int, std::vector<geometry::Point2>> by_id;
  for (std::size_t i = 0; i < plants.size(); ++i) {
    if (plants[i].kind == PlantKind::crop) by_id[row_ids[i]].push_back({plants[i].x, plants[i].y});
  }
  std::vector<std::vector<geometry::Point2>> rows;
  for (auto& [id, crops] : by_id) rows.push_back(std::move(crops));
  return layout_from_groups(rows, source);
}

LaneLine FieldLayout::lane(int k) const {
  if (has_lines()) return lane_lines.at(static_cast<std::size_t>(k));
  return {XCurve::straight(lane_y(k), crop_x_min, crop_x_max), crop_x_min, crop_x_max};
}

int FieldLayout::lane_at(double x, double y) const {
  if (!has_lines()) {
    const int lane = static_cast<int>(std::floor((y - first_row_y) / row_spacing));
    return lane >= 0 && lane < lane_count() ? lane : -1;
  }
  if (y < row_lines.front().y_at(x)) return -1;
  for (std::size_t k = 0; k + 1 < row_lines.size(); ++k) {
    if (y < row_lines[k + 1].y_at(x)) return static_cast<int>(k);
  }
  return -1;
}

double FieldLayout::lane_width(int k, double x) const {
  if (!has_lines()) return row_spacing;
  const auto i = static_cast<std::size_t>(k);
  return row_gap_at(row_lines.at(i), row_lines.at(i + 1), x);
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
  const auto row_column = std::find(header.begin(), header.end(), "row");
  const bool has_rows = row_column != header.end();
  const auto row_at = static_cast<std::size_t>(row_column - header.begin());
  // The obstacles' optional columns; an empty cell or a missing column takes the default.
  constexpr std::array<std::string_view, 6> kObstacleColumns{"length", "width",   "vx",
                                                             "vy",     "t_start", "t_end"};
  std::array<std::optional<std::size_t>, 6> obstacle_at{};
  for (std::size_t c = 0; c < kObstacleColumns.size(); ++c) {
    const auto it = std::find(header.begin(), header.end(), kObstacleColumns[c]);
    if (it != header.end()) obstacle_at[c] = static_cast<std::size_t>(it - header.begin());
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
    ObstacleKind obstacle_kind{};
    if (kind == "crop") {
      p.kind = PlantKind::crop;
    } else if (kind == "weed") {
      p.kind = PlantKind::weed;
    } else if (parse_obstacle_kind(kind, obstacle_kind)) {
      field.obstacles.push_back(parse_obstacle(cells, obstacle_kind, p.x, p.y, column_at[3],
                                               obstacle_at, source, line_no));
      if (has_rows && !cells[row_at].empty())
        fail(source, line_no, "column 'row': an obstacle has no row (leave it empty)");
      continue;
    } else {
      fail(source, line_no,
           "unknown kind '" + std::string(kind) + "' (expected crop, weed, box, post or person)");
    }
    p.radius = parse_number(cells[column_at[3]], "radius", source, line_no);
    if (p.radius <= 0.0) fail(source, line_no, "radius must be positive");
    if (has_rows) field.row_ids.push_back(parse_row_id(cells[row_at], p.kind, source, line_no));
    field.plants.push_back(p);
  }
  if (field.crop_count() == 0) fail(source, line_no, "no crop in the file");
  if (layout) {
    field.layout = *layout;
    fill_crop_extent(field.plants, field.layout);
  } else {
    try {
      field.layout = has_rows ? layout_from_rows(field.plants, field.row_ids, source)
                              : derive_layout(field.plants, source);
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
  const bool rows = field.row_ids.size() == field.plants.size();
  const bool obstacles = !field.obstacles.empty();
  out << (rows ? "x,y,kind,radius,row" : "x,y,kind,radius")
      << (obstacles ? ",length,width,vx,vy,t_start,t_end\n" : "\n") << std::setprecision(17);
  for (std::size_t i = 0; i < field.plants.size(); ++i) {
    const Plant& p = field.plants[i];
    out << p.x << ',' << p.y << ',' << (p.kind == PlantKind::crop ? "crop" : "weed") << ','
        << p.radius;
    if (rows) {
      out << ',';
      if (p.kind == PlantKind::crop) out << field.row_ids[i];
    }
    out << (obstacles ? ",,,,,,\n" : "\n");
  }
  for (const Obstacle& o : field.obstacles) {
    out << o.x << ',' << o.y << ',' << to_string(o.kind) << ',' << o.radius << (rows ? "," : "")
        << ',' << o.length << ',' << o.width << ',' << o.vx << ',' << o.vy << ',' << o.t_start
        << ',' << o.t_end << '\n';
  }
  if (!out) throw FieldError(path.string() + ":0: write failed");
}

}  // namespace engrais::sim
