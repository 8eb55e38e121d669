#include "engrais/experiments/stress_report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "engrais/experiments/bench_stats.hpp"
#include "engrais/sim/run_outputs.hpp"
#include "report_text.hpp"

namespace engrais::experiments {
namespace {

using report_text::csv_exact;
using report_text::csv_number;
using report_text::csv_text;
using report_text::fmt;
using report_text::md_text;
using report_text::percent;
using report_text::write_file;

constexpr std::size_t kListedCrushes = 4;

const sim::Field* field_named(const std::vector<BenchField>& fields, const std::string& name) {
  for (const auto& f : fields)
    if (f.field.name == name) return &f.field;
  return nullptr;
}

std::vector<const RunRecord*> sorted_runs(const std::vector<RunRecord>& records) {
  std::vector<const RunRecord*> out;
  for (const auto& r : records) out.push_back(&r);
  std::stable_sort(out.begin(), out.end(), [](const RunRecord* a, const RunRecord* b) {
    if (a->algorithm != b->algorithm) return a->algorithm < b->algorithm;
    if (a->seed != b->seed) return a->seed < b->seed;
    return a->field < b->field;
  });
  return out;
}

std::size_t lanes_to_drive(const RunRecord& r) {
  return r.lanes_required > 0 ? r.lanes_required : r.lane_count;
}

double xtrack_rms(const RunRecord& r) {
  return r.mse_samples > 0 ? std::sqrt(r.mse) : std::nan("");
}

// What ended the drive, in the FSM's words.
std::string ending(const RunRecord& r) {
  std::string what;
  if (r.final_state == "End") {
    what = "End";
  } else if (r.final_state == "Lost") {
    what = "Lost";
  } else {
    what = "time limit (" + fmt("%.0f", r.sim_time_s) + " s) in state " +
           (r.final_state.empty() ? std::string("none") : r.final_state);
  }
  if (!r.final_reason.empty()) what += ": " + r.final_reason;
  return what + " (lanes driven " + std::to_string(r.lanes_driven) + "/" +
         std::to_string(lanes_to_drive(r)) + ")";
}

std::string pose_text(const geometry::Pose2& p) {
  return fmt("%.2f", p.x) + ", " + fmt("%.2f", p.y) + ", " + fmt("%.3f", p.yaw);
}

std::string field_value(const sim::Field* f, const std::string& key) {
  if (!f) return "";
  for (const auto& [k, v] : f->drawn)
    if (k == key) return v;
  return "";
}

}  // namespace

FailureExplained explain_failure(const RunRecord& r, const sim::Field& field) {
  FailureExplained out;
  if (r.success && r.error.empty()) return out;
  out.x = r.final_pose.x;
  out.y = r.final_pose.y;
  if (!r.error.empty()) {
    out.cause = "run error: " + r.error;
    out.x = r.start.x;
    out.y = r.start.y;
  } else if (r.crops_crushed > 0) {
    std::string list;
    for (std::size_t i = 0; i < r.crushed.size() && i < kListedCrushes; ++i) {
      const auto& c = r.crushed[i];
      list += (i ? "; " : "") + std::string("(") + fmt("%.2f", c.x) + ", " + fmt("%.2f", c.y) +
              ") at " + fmt("%.1f", c.t) + " s";
    }
    if (r.crushed.size() > kListedCrushes)
      list += "; and " + std::to_string(r.crushed.size() - kListedCrushes) + " more";
    out.cause = std::to_string(r.crops_crushed) + (r.crops_crushed == 1 ? " crop" : " crops") +
                " crushed" + (list.empty() ? "" : ": " + list);
    if (r.lanes_driven < lanes_to_drive(r)) out.cause += "; then " + ending(r);
    if (!r.crushed.empty()) {
      // The place is the robot's, when it first touched a crop.
      const double t = r.crushed.front().t;
      out.x = r.crushed.front().x;
      out.y = r.crushed.front().y;
      double best = std::numeric_limits<double>::infinity();
      for (const auto& s : r.trajectory) {
        if (std::abs(s.t - t) < best) {
          best = std::abs(s.t - t);
          out.x = s.x;
          out.y = s.y;
        }
      }
    }
  } else {
    out.cause = ending(r);
  }
  out.lane = field.layout.lane_at(out.x, out.y);
  return out;
}

double distance_per_failure(const std::vector<const RunRecord*>& runs) {
  double distance = 0.0;
  std::size_t failures = 0;
  for (const RunRecord* r : runs) {
    distance += r->distance_m;
    failures += r->success && r->error.empty() ? 0 : 1;
  }
  return failures ? distance / static_cast<double>(failures)
                  : std::numeric_limits<double>::infinity();
}

std::string failure_figure_name(const RunRecord& r) {
  std::string stem = r.field + "_" + r.algorithm;
  for (auto& c : stem)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  return "failures/" + stem + ".svg";
}

std::string stress_runs_csv(const std::vector<RunRecord>& records,
                            const std::vector<BenchField>& fields) {
  std::ostringstream o;
  o << "algorithm,field,seed,success,crops_crushed,crushed_at,lanes_driven,lanes_required,"
       "lane_count,distance_m,xtrack_rms_m,mse_samples,start_x,start_y,start_yaw,start_along_m,"
       "start_offset_m,start_yaw_rel_rad,final_state,final_reason,final_x,final_y,failure_cause,"
       "failure_x,failure_y,failure_lane,sim_time_s,wall_time_s,error\n";
  for (const RunRecord* r : sorted_runs(records)) {
    std::string crushed;
    for (const auto& c : r->crushed)
      crushed += (crushed.empty() ? "" : ";") + fmt("%.3f", c.x) + ":" + fmt("%.3f", c.y);
    const sim::Field* field = field_named(fields, r->field);
    const FailureExplained why = field ? explain_failure(*r, *field) : FailureExplained{};
    const bool failed = !why.cause.empty();
    o << csv_text(r->algorithm) << ',' << csv_text(r->field) << ',' << r->seed << ','
      << (r->success ? 1 : 0) << ',' << r->crops_crushed << ',' << csv_text(crushed) << ','
      << r->lanes_driven << ',' << lanes_to_drive(*r) << ',' << r->lane_count << ','
      << csv_number(r->distance_m) << ',' << csv_number(xtrack_rms(*r)) << ',' << r->mse_samples
      << ',' << csv_exact(r->start.x) << ',' << csv_exact(r->start.y) << ','
      << csv_exact(r->start.yaw) << ',' << csv_number(r->start_along) << ','
      << csv_number(r->start_offset) << ',' << csv_number(r->start_yaw) << ','
      << csv_text(r->final_state) << ',' << csv_text(r->final_reason) << ','
      << csv_number(r->final_pose.x) << ',' << csv_number(r->final_pose.y) << ','
      << csv_text(why.cause) << ',' << (failed ? csv_number(why.x) : "") << ','
      << (failed ? csv_number(why.y) : "") << ',' << (failed ? std::to_string(why.lane) : "") << ','
      << csv_number(r->sim_time_s) << ',' << csv_number(r->wall_time_s) << ',' << csv_text(r->error)
      << '\n';
  }
  return o.str();
}

std::string stress_fields_csv(const std::vector<BenchField>& fields) {
  std::vector<std::string> keys;
  for (const auto& f : fields)
    for (const auto& [k, v] : f.field.drawn)
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  std::ostringstream o;
  o << "field,spec,seed,crops,weeds,lanes";
  for (const auto& k : keys) o << ',' << k;
  o << '\n';
  for (const auto& f : fields) {
    o << csv_text(f.field.name) << ',' << csv_text(f.spec) << ','
      << (f.seed ? std::to_string(*f.seed) : "") << ',' << f.field.crop_count() << ','
      << f.field.weed_count() << ',' << f.field.layout.lane_count();
    for (const auto& k : keys) o << ',' << csv_text(field_value(&f.field, k));
    o << '\n';
  }
  return o.str();
}

std::string stress_report_markdown(const std::vector<RunRecord>& records, const ReportContext& ctx,
                                   const std::vector<BenchField>& fields) {
  std::ostringstream o;
  o << "# Engrais stress suite\n\n"
    << fields.size() << " fields drawn from the parametric field family (`generated:family:SEED`, "
    << "seeds " << ctx.first_seed << " to " << ctx.first_seed + fields.size() - 1
    << "; sim/include/engrais/sim/field_family.hpp lists the ranges), each driven once per "
       "algorithm with the field's seed as the run seed, "
    << (ctx.lanes ? "at most " + std::to_string(*ctx.lanes) + " lanes" : std::string("every lane"))
    << " of each field, "
    << (ctx.start_jitter ? "from a random start pose in the first lane (up to 3 m before its "
                           "first plants, both wheels clear of its rows, turned up to 0.35 rad)"
                         : "from the centred start at lane 0's first plants")
    << ".\n\n"
    << "Command:\n\n```sh\n"
    << ctx.command_line << "\n```\n\n"
    << "Machine: " << ctx.machine.cpu_model << ", " << ctx.machine.cores << " cores, "
    << ctx.machine.os << "; " << ctx.jobs << " run(s) at once; " << fmt("%.0f", ctx.total_wall_s)
    << " s wall in all.\n\n";

  o << "## Per algorithm\n\n"
    << "A run succeeds when it drives every lane it must end to end (a continuous stay between "
       "the lane's two rows from its first to its last crop, 0.5 m margins) and crushes no crop. "
       "Distance per failure is the distance driven over all runs divided by the failed runs "
       "(the field robots' mean distance between interventions). Cross-track RMS is the root of "
       "the mean squared distance to the lane centre line over every sample inside a lane, 1 m "
       "from its ends, pooled over the runs.\n\n"
    << "| algorithm | runs | succeeded | 95 % interval | crops crushed (runs) | lanes driven | "
       "distance driven | distance per failure | cross-track RMS | run RMS median / max |\n"
    << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& a : ctx.algorithms) {
    std::vector<const RunRecord*> runs;
    for (const auto& r : records)
      if (r.algorithm == a) runs.push_back(&r);
    std::size_t ok = 0, crushed = 0, crush_runs = 0, driven = 0, required = 0, samples = 0;
    double distance = 0.0, sq = 0.0;
    std::vector<double> rms;
    for (const RunRecord* r : runs) {
      ok += r->success && r->error.empty();
      crushed += r->crops_crushed;
      crush_runs += r->crops_crushed > 0;
      driven += std::min(r->lanes_driven, lanes_to_drive(*r));
      required += lanes_to_drive(*r);
      distance += r->distance_m;
      if (r->mse_samples > 0) {
        sq += r->mse * static_cast<double>(r->mse_samples);
        samples += r->mse_samples;
        rms.push_back(xtrack_rms(*r));
      }
    }
    const Interval ci = wilson_interval(ok, runs.size());
    const double per_failure = distance_per_failure(runs);
    o << "| " << a << " | " << runs.size() << " | " << ok << " ("
      << percent(runs.empty() ? 0.0 : static_cast<double>(ok) / static_cast<double>(runs.size()))
      << ") | " << percent(ci.low) << " - " << percent(ci.high) << " | " << crushed << " ("
      << crush_runs << ") | " << driven << "/" << required << " | "
      << fmt("%.2f", distance / 1000.0) << " km | "
      << (std::isfinite(per_failure) ? fmt("%.0f", per_failure) + " m"
                                     : "no failure in " + fmt("%.0f", distance) + " m")
      << " | "
      << (samples ? fmt("%.2f", 100.0 * std::sqrt(sq / static_cast<double>(samples))) + " cm"
                  : std::string("n/a"))
      << " | "
      << (rms.empty() ? std::string("n/a")
                      : fmt("%.2f", 100.0 * percentile(rms, 0.5)) + " / " +
                            fmt("%.2f", 100.0 * *std::max_element(rms.begin(), rms.end())) + " cm")
      << " |\n";
  }

  o << "\n## Failures\n\n";
  std::size_t failures = 0;
  std::ostringstream rows;
  for (const RunRecord* r : sorted_runs(records)) {
    const sim::Field* field = field_named(fields, r->field);
    if (!field) continue;
    const FailureExplained why = explain_failure(*r, *field);
    if (why.cause.empty()) continue;
    ++failures;
    rows << "| " << r->algorithm << " | " << r->field << " | "
         << fmt("%.2f", r->start_along) + ", " + fmt("%.2f", r->start_offset) + ", " +
                fmt("%.3f", r->start_yaw)
         << " | " << md_text(why.cause) << " | " << fmt("%.2f", why.x) << ", " << fmt("%.2f", why.y)
         << " | " << (why.lane >= 0 ? std::to_string(why.lane) : std::string("outside")) << " | "
         << (r->trajectory.empty() ? std::string("-") : "[svg](" + failure_figure_name(*r) + ")")
         << " |\n";
  }
  if (failures == 0) {
    o << "None.\n";
  } else {
    o << failures << " failed run(s). Start: along lane 0 from its first plants (m, negative "
      << "before them), offset to its left (m), yaw to it (rad). Place: the robot at the first "
      << "crush, else where it stopped, with the lane it stood in.\n\n"
      << "| algorithm | field | start | cause | place x, y (m) | lane | figure |\n"
      << "|---|---|---|---|---|---|---|\n"
      << rows.str();
  }

  o << "\n## Fields\n\n"
    << "As drawn (fields.csv has the holes in full). Result per algorithm: ok, or what failed.\n\n"
    << "| field | D (m) | in-row (m) | jitter (m) | rows | length (m) | radius (m) | ragged (m) | "
       "holes | weeds |";
  for (const auto& a : ctx.algorithms) o << ' ' << a << " |";
  o << "\n|---|---|---|---|---|---|---|---|---|---|";
  for (std::size_t i = 0; i < ctx.algorithms.size(); ++i) o << "---|";
  o << '\n';
  for (const auto& f : fields) {
    const sim::Field* p = &f.field;
    std::string holes = field_value(p, "holes");
    holes = holes.substr(0, holes.find(':'));
    o << "| " << p->name << " | " << field_value(p, "row_spacing_m") << " | "
      << field_value(p, "plant_spacing_m") << " | " << field_value(p, "jitter_m") << " | "
      << field_value(p, "rows") << " | " << field_value(p, "row_length_m") << " | "
      << field_value(p, "radius_m") << " | " << field_value(p, "ragged_m") << " | " << holes
      << " | " << field_value(p, "weeds") << " |";
    for (const auto& a : ctx.algorithms) {
      std::string cell = "-";
      for (const auto& r : records) {
        if (r.algorithm != a || r.field != p->name) continue;
        if (r.success && r.error.empty()) {
          cell = "ok";
        } else if (!r.error.empty()) {
          cell = "error";
        } else if (r.crops_crushed > 0) {
          cell = std::to_string(r.crops_crushed) + " crushed";
        } else {
          cell = (r.final_state.empty() ? std::string("time limit") : r.final_state) + " " +
                 std::to_string(r.lanes_driven) + "/" + std::to_string(lanes_to_drive(r));
        }
      }
      o << ' ' << cell << " |";
    }
    o << '\n';
  }
  return o.str();
}

void write_stress_outputs(const std::filesystem::path& dir, const std::vector<RunRecord>& records,
                          const ReportContext& ctx, const std::vector<BenchField>& fields) {
  std::filesystem::create_directories(dir / "failures");
  write_file(dir / "runs.csv", stress_runs_csv(records, fields));
  write_file(dir / "fields.csv", stress_fields_csv(fields));
  write_file(dir / "report.md", stress_report_markdown(records, ctx, fields));
  for (const auto& r : records) {
    const sim::Field* field = field_named(fields, r.field);
    if (!field || r.trajectory.empty()) continue;
    const FailureExplained why = explain_failure(r, *field);
    if (why.cause.empty()) continue;
    sim::write_trajectories_svg(dir / failure_figure_name(r), *field,
                                {sim::PlotTrajectory{r.algorithm, r.trajectory, r.crushed}},
                                r.field + " - " + r.algorithm + " - start " + pose_text(r.start) +
                                    " - " + why.cause.substr(0, 90));
  }
}

}  // namespace engrais::experiments
