// Labelling of points to lines by the energy of equation (1) of docs/design/findlines.md:
//   E = sum_p D_p(L(p)) + sum_{(p,q) in N} w_pq [L(p) != L(q)]        (Potts smoothness)
// with D_p(line) = perpendicular distance when it is below outlier_distance (a point farther than
// that may not take the line: the method's outlier threshold, kept as a hard constraint) and
// D_p(L_empty) = outlier_penalty. L_empty is a label like any other.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "engrais/findlines/line_fit.hpp"
#include "engrais/findlines/neighbourhood.hpp"
#include "engrais/geometry/types.hpp"

namespace engrais::findlines {

inline constexpr std::int32_t kOutlierLabel = -1;

struct LabellingProblem {
  std::span<const geometry::Point2> points;
  std::span<const LineCoefficients> lines;       // label j >= 0 is lines[j]
  const Neighbourhood* neighbourhood = nullptr;  // null: no smoothness term
  double outlier_penalty = 3.0;
  double outlier_distance = 0.2;
};

// +infinity when some point carries a line it may not take.
double labelling_energy(const LabellingProblem& problem, std::span<const std::int32_t> labels);

// The original's labelling: nearest admissible line, else L_empty (ignores the smoothness term).
void greedy_labelling(const LabellingProblem& problem, std::span<std::int32_t> labels);

struct ExpansionStats {
  std::size_t cycles = 0;  // sweeps over the labels
  std::size_t cuts = 0;    // max-flow problems solved
  std::size_t moves = 0;   // expansions that changed at least one label
};

// Alpha-expansion (Boykov, Veksler, Zabih 2001): for each label alpha in turn, the best move
// "any subset of points switches to alpha" is a minimum s-t cut, solved by MinCut (min_cut.hpp,
// which says why it is not Boost.Graph's max-flow). Only points that may take alpha enter the
// graph; the others are constants, which keeps each cut as small as the line's 2 * outlier_distance
// band. A move never raises the energy, so the energy is non-increasing from one expansion to the
// next. Reuse one object to reuse its buffers; not thread-safe.
class AlphaExpansion {
 public:
  AlphaExpansion();
  ~AlphaExpansion();
  AlphaExpansion(AlphaExpansion&&) noexcept;
  AlphaExpansion& operator=(AlphaExpansion&&) noexcept;

  // Improves `labels` in place (labels.size() == points.size()). An inadmissible or out-of-range
  // starting label is replaced by L_empty first. When `energy_trace` is given it receives the
  // energy before the first move and after every expansion.
  ExpansionStats run(const LabellingProblem& problem, std::span<std::int32_t> labels,
                     std::size_t max_cycles, std::vector<double>* energy_trace = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace engrais::findlines
