// Files a run leaves behind: trajectory.csv, summary.json, trajectory.svg (and multi-run plots).
#pragma once

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "engrais/sim/field.hpp"
#include "engrais/sim/scoring.hpp"

namespace engrais::sim {

struct TrajectorySample {
  double t = 0.0;
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

struct RunSummary {
  std::string field;  // field name
  std::string label;  // e.g. the algorithm
  Score score;
  double sim_time = 0.0;                     // s of simulated time
  double wall_time = 0.0;                    // s of wall-clock time, measured by the caller
  std::map<std::string, double> extra;       // free numbers, e.g. findlines timing
  std::map<std::string, std::string> notes;  // free strings
};

// Header `t,x,y,yaw`; every value printed with 6 decimals. Throws std::runtime_error on I/O error.
void write_trajectory_csv(const std::filesystem::path& path,
                          const std::vector<TrajectorySample>& samples);

// trajectory.csv written sample by sample as a run goes, in write_trajectory_csv's format, so that
// a long run keeps no trajectory in memory. Throws std::runtime_error on I/O error.
class TrajectoryCsvWriter {
 public:
  explicit TrajectoryCsvWriter(const std::filesystem::path& path);
  void add(const TrajectorySample& sample);
  // Flushes and checks the stream; the destructor closes without checking.
  void close();

 private:
  std::filesystem::path path_;
  std::ofstream out_;
};

// A trajectory for drawing, held to at most `capacity` samples: once full, every other sample is
// dropped and only every 2nd, 4th, ... sample is kept from then on. A path of up to `capacity`
// samples is kept whole; a longer one keeps its first and latest samples and an even spacing.
class ThinnedTrajectory {
 public:
  explicit ThinnedTrajectory(std::size_t capacity = 16384);
  void add(const TrajectorySample& sample);
  // The kept samples, the latest one last even when it falls between the kept spacing.
  std::vector<TrajectorySample> samples() const;
  std::size_t stride() const { return stride_; }

 private:
  std::size_t capacity_;
  std::size_t stride_ = 1;
  std::size_t seen_ = 0;
  std::vector<TrajectorySample> kept_;
  TrajectorySample latest_;
};

// {"field", "label", "success", "crops_crushed": n, "crushed": [{"x","y","t"}...],
//  "lanes_driven": n, "lane_count": n, "lanes": [bool...], "mse": x|null, "mse_samples": n,
//  "sim_time_s", "wall_time_s", "real_time_factor", "extra": {...}, "notes": {...}}
std::string summary_json(const RunSummary& summary);
void write_summary_json(const std::filesystem::path& path, const RunSummary& summary);

// One trajectory to draw; `crushed` are marked in the path's colour.
struct PlotTrajectory {
  std::string label;
  std::vector<TrajectorySample> samples;
  std::vector<CrushedCrop> crushed;
};

// Crops green, weeds red, dashed lane centre lines, each path in its own colour with a legend
// entry, crushed crops as crosses, a metre-ticked frame and a title.
std::string trajectories_svg(const Field& field, const std::vector<PlotTrajectory>& paths,
                             const std::string& title);
void write_trajectories_svg(const std::filesystem::path& path, const Field& field,
                            const std::vector<PlotTrajectory>& paths, const std::string& title);
void write_trajectory_svg(const std::filesystem::path& path, const Field& field,
                          const std::vector<TrajectorySample>& samples,
                          const std::vector<CrushedCrop>& crushed, const std::string& title);

}  // namespace engrais::sim
