// A simulated field: the plant list the lidars see and the row/lane layout the scorer needs.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engrais/sim/field_lines.hpp"
#include "engrais/sim/obstacles.hpp"

namespace engrais::sim {

enum class PlantKind { crop, weed };

// One plant; `radius` is the stem's, which is what the lidars hit and what a wheel crushes.
struct Plant {
  double x = 0.0;
  double y = 0.0;
  PlantKind kind = PlantKind::crop;
  double radius = 0.02;
};

// Rows run along +x. Row k has its centre line at y = first_row_y + k * row_spacing; lane k lies
// between rows k and k + 1, at lane_y(k). For the paper fields first_row_y = -D/2, so lanes sit
// at y = 0, D, ..., 4D.
//
// Rows that bow or end at different x carry their geometry as well: `row_lines` (one centre line
// per row, in increasing y) and `lane_lines` (lane k's centre line between rows k and k + 1, and
// its own x extent). Without them (the paper fields' nominal layout) every lane is the straight
// line lane_y(k) over the crop extent of the whole field. With them, row_spacing, first_row_y and
// the crop extent are summaries (median spacing, row 0 at the first crop) for whoever wants one
// number; scoring uses the lines.
struct FieldLayout {
  double row_spacing = 1.0;
  double first_row_y = -0.5;
  int row_count = 6;
  double crop_x_min = 0.0;  // x of the first crop (over all rows)
  double crop_x_max = 0.0;  // x of the last crop (over all rows)
  std::vector<XCurve> row_lines;
  std::vector<LaneLine> lane_lines;

  int lane_count() const { return row_count > 1 ? row_count - 1 : 0; }
  double row_y(int k) const { return first_row_y + k * row_spacing; }
  double lane_y(int k) const { return first_row_y + (k + 0.5) * row_spacing; }

  // Both sets, consistent with row_count; anything else is read as the straight layout.
  bool has_lines() const {
    return !lane_lines.empty() && lane_lines.size() + 1 == row_lines.size() &&
           static_cast<int>(row_lines.size()) == row_count;
  }
  // Lane k as a line, from lane_lines or the straight nominal lane.
  LaneLine lane(int k) const;
  // The lane whose two rows enclose (x, y) (rows continued past their ends), or -1.
  int lane_at(double x, double y) const;
  // Row spacing across the rows of lane k at x.
  double lane_width(int k, double x) const;
};

struct Field {
  std::string name;    // "engrais1" or the file stem
  std::string source;  // file it was read from, or "generated"
  std::vector<Plant> plants;
  FieldLayout layout;
  // Row id of each plant as the file gave it (-1 for weeds), or empty when it gave none.
  std::vector<int> row_ids;
  // What a generator drew for this field (name, value), in drawing order; empty for files.
  std::vector<std::pair<std::string, std::string>> drawn;
  // Boxes, posts and people (kind box, post or person in the CSV): seen by the lidars, never rows.
  std::vector<Obstacle> obstacles;

  std::size_t crop_count() const;
  std::size_t weed_count() const;
};

// Thrown for any malformed field file; what() reads "<file>:<line>: <problem>".
class FieldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Parses a CSV with the header `x,y,kind,radius` and optionally `row` (columns in any order, extra
// columns ignored). Kinds crop and weed are plants; box, post and person are obstacles, sized and
// moved by the optional columns length, width, vx, vy, t_start, t_end (obstacles.hpp). `row` is an
// integer row id per crop and empty for weeds; rows are ordered by their position across the field,
// not by id. `source` names the input in error messages. The layout comes from the row ids
// (layout_from_rows) when the file has them, else from the crops alone (derive_layout), unless
// `layout` is given.
Field parse_field_csv(std::istream& in, const std::string& source,
                      std::optional<FieldLayout> layout = std::nullopt);
Field load_field_csv(const std::filesystem::path& path,
                     std::optional<FieldLayout> layout = std::nullopt);

// Derives the layout from the crops alone: crop y values are split into rows at gaps larger than
// half the widest gap, each row is represented by its median y, and the spacing and the first
// row line come from a least-squares fit of those medians against the row index. The medians make
// it insensitive to scatter and to a few stray crops; holes along x do not matter.
//
// When the rows so found do not hold their crops (a bowed field: the y ranges of the rows overlap,
// or crops lie far from their row's line), the rows are found along the field instead: the common
// bow (a least-squares parabola through every crop) is taken out, the remainders are split into
// rows as above, each row gets its fitted centre line (fit_row_curve), and the lanes lie between
// adjacent rows' lines. Either way the layout carries lane lines with each lane's own x extent.
FieldLayout derive_layout(const std::vector<Plant>& plants, const std::string& source = "field");

// The layout from a row id per plant (-1 for weeds): one fitted centre line per row, rows sorted
// across the field, lanes between adjacent rows. Throws FieldError naming `source`.
FieldLayout layout_from_rows(const std::vector<Plant>& plants, const std::vector<int>& row_ids,
                             const std::string& source = "field");

// Nominal metadata of the four paper fields (D = 1.5, 1.0, 1.3, 1.0; 6 rows from y = -D/2),
// or nullopt for any other name. The crop x extent is filled from the plants when loading.
std::optional<FieldLayout> paper_field_layout(std::string_view name);

// `name_or_path` is either `engrais1`..`engrais4` (looked up as <fields_dir>/<name>.csv) or a
// path to a CSV. Throws FieldError when nothing matches.
std::filesystem::path resolve_field_path(std::string_view name_or_path,
                                         const std::filesystem::path& fields_dir);

// `generated:RULE[:SEED]` (RULE engrais1..engrais4, SEED 1 when omitted): a new field drawn with
// that paper field's generation rule (field_generator.hpp) from std::mt19937_64(SEED), named
// RULE-genSEED (e.g. engrais3-gen7). RULE `family` draws from the parametric field family
// instead (field_family.hpp), named family-genSEED. Throws FieldError naming the spec when it is
// malformed.
bool is_generated_field_spec(std::string_view spec);
Field generated_field(std::string_view spec);

// Resolves and loads, or generates (above) for a `generated:` spec. A paper field (by name, or by
// a file named engrais1..4.csv) gets its nominal layout; any other file gets the derived one.
Field load_field(std::string_view name_or_path, const std::filesystem::path& fields_dir);

// Writes the plant list in the same CSV format (round-trips through parse_field_csv), with the
// `row` column when the field has row ids.
void write_field_csv(const Field& field, const std::filesystem::path& path);

}  // namespace engrais::sim
