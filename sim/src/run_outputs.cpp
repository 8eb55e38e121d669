#include "engrais/sim/run_outputs.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace engrais::sim {
namespace {

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path.string() + ": cannot open for writing");
  out << text;
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

// Shortest round-tripping representation; JSON has no NaN or infinity, so those become null.
std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  std::array<char, 32> buf{};
  const auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return ec == std::errc{} ? std::string(buf.data(), ptr) : "null";
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      default:
        if (u < 0x20) {
          char esc[8];
          std::snprintf(esc, sizeof esc, "\\u%04x", u);
          out += esc;
        } else {
          out += ch;  // UTF-8 passes through unchanged, as JSON allows
        }
    }
  }
  return out + "\"";
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    switch (ch) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        if (static_cast<unsigned char>(ch) >= 0x20 || ch == '\t' || ch == '\n') out += ch;
    }
  }
  return out;
}

}  // namespace

namespace {

constexpr const char* kTrajectoryHeader = "t,x,y,yaw\n";

void append_sample(std::string& text, const TrajectorySample& s) {
  char line[128];
  std::snprintf(line, sizeof line, "%.6f,%.6f,%.6f,%.6f\n", s.t, s.x, s.y, s.yaw);
  text += line;
}

}  // namespace

void write_trajectory_csv(const std::filesystem::path& path,
                          const std::vector<TrajectorySample>& samples) {
  std::string text = kTrajectoryHeader;
  text.reserve(samples.size() * 40 + 16);
  for (const TrajectorySample& s : samples) append_sample(text, s);
  write_text(path, text);
}

TrajectoryCsvWriter::TrajectoryCsvWriter(const std::filesystem::path& path)
    : path_(path), out_(path, std::ios::binary) {
  if (!out_) throw std::runtime_error(path.string() + ": cannot open for writing");
  out_ << kTrajectoryHeader;
}

void TrajectoryCsvWriter::add(const TrajectorySample& sample) {
  std::string text;
  append_sample(text, sample);
  out_ << text;
}

void TrajectoryCsvWriter::close() {
  out_.close();
  if (!out_) throw std::runtime_error(path_.string() + ": write failed");
}

ThinnedTrajectory::ThinnedTrajectory(std::size_t capacity)
    : capacity_(std::max<std::size_t>(capacity, 2)) {
  kept_.reserve(capacity_);
}

void ThinnedTrajectory::add(const TrajectorySample& sample) {
  latest_ = sample;
  if (seen_++ % stride_ != 0) return;
  if (kept_.size() == capacity_) {
    // Keeps samples 0, 2, 4, ... of the kept ones: indices that are multiples of the new stride.
    std::size_t n = 0;
    for (std::size_t i = 0; i < kept_.size(); i += 2) kept_[n++] = kept_[i];
    kept_.resize(n);
    stride_ *= 2;
    if ((seen_ - 1) % stride_ != 0) return;
  }
  kept_.push_back(sample);
}

std::vector<TrajectorySample> ThinnedTrajectory::samples() const {
  std::vector<TrajectorySample> out = kept_;
  if (seen_ > 0 && (seen_ - 1) % stride_ != 0) out.push_back(latest_);
  return out;
}

std::string summary_json(const RunSummary& s) {
  std::ostringstream o;
  o << "{\n  \"field\": " << json_string(s.field) << ",\n  \"label\": " << json_string(s.label)
    << ",\n  \"success\": " << (s.score.success ? "true" : "false")
    << ",\n  \"crops_crushed\": " << s.score.crushed.size() << ",\n  \"crushed\": [";
  for (std::size_t i = 0; i < s.score.crushed.size(); ++i) {
    const CrushedCrop& c = s.score.crushed[i];
    o << (i ? ",\n    " : "\n    ") << "{\"plant\": " << c.plant_index
      << ", \"x\": " << json_number(c.x) << ", \"y\": " << json_number(c.y)
      << ", \"t\": " << json_number(c.t) << "}";
  }
  o << (s.score.crushed.empty() ? "]" : "\n  ]");
  o << ",\n  \"obstacles_touched\": " << s.score.obstacle_contacts.size()
    << ",\n  \"obstacle_contacts\": [";
  for (std::size_t i = 0; i < s.score.obstacle_contacts.size(); ++i) {
    const ObstacleContact& c = s.score.obstacle_contacts[i];
    o << (i ? ",\n    " : "\n    ") << "{\"obstacle\": " << c.obstacle
      << ", \"x\": " << json_number(c.x) << ", \"y\": " << json_number(c.y)
      << ", \"t\": " << json_number(c.t) << "}";
  }
  o << (s.score.obstacle_contacts.empty() ? "]" : "\n  ]");
  o << ",\n  \"lanes_driven\": " << s.score.lanes_driven_count()
    << ",\n  \"lane_count\": " << s.score.lanes_driven.size() << ",\n  \"lanes\": [";
  for (std::size_t i = 0; i < s.score.lanes_driven.size(); ++i) {
    o << (i ? ", " : "") << (s.score.lanes_driven[i] ? "true" : "false");
  }
  o << "],\n  \"mse\": " << json_number(s.score.mse)
    << ",\n  \"mse_samples\": " << s.score.mse_samples
    << ",\n  \"sim_time_s\": " << json_number(s.sim_time)
    << ",\n  \"wall_time_s\": " << json_number(s.wall_time) << ",\n  \"real_time_factor\": "
    << json_number(s.wall_time > 0.0 ? s.sim_time / s.wall_time
                                     : std::numeric_limits<double>::quiet_NaN());
  const auto write_map = [&o](const char* name, const auto& map, const auto& value) {
    o << ",\n  \"" << name << "\": {";
    bool first = true;
    for (const auto& [k, v] : map) {
      o << (first ? "\n    " : ",\n    ") << json_string(k) << ": " << value(v);
      first = false;
    }
    o << (map.empty() ? "}" : "\n  }");
  };
  write_map("extra", s.extra, [](double v) { return json_number(v); });
  write_map("notes", s.notes, [](const std::string& v) { return json_string(v); });
  o << "\n}\n";
  return o.str();
}

void write_summary_json(const std::filesystem::path& path, const RunSummary& summary) {
  write_text(path, summary_json(summary));
}

std::string trajectories_svg(const Field& field, const std::vector<PlotTrajectory>& paths,
                             const std::string& title) {
  // World extent: every plant and every path, padded, with whole-metre bounds for the ticks.
  double x0 = 0.0, x1 = 1.0, y0 = 0.0, y1 = 1.0;
  bool any = false;
  const auto grow = [&](double x, double y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return;
    x0 = any ? std::min(x0, x) : x;
    x1 = any ? std::max(x1, x) : x;
    y0 = any ? std::min(y0, y) : y;
    y1 = any ? std::max(y1, y) : y;
    any = true;
  };
  for (const Plant& p : field.plants) grow(p.x, p.y);
  for (const PlotTrajectory& t : paths) {
    for (const TrajectorySample& s : t.samples) grow(s.x, s.y);
  }
  x0 = std::floor(x0 - 0.5);
  x1 = std::ceil(x1 + 0.5);
  y0 = std::floor(y0 - 0.5);
  y1 = std::ceil(y1 + 0.5);
  x1 = std::max(x1, x0 + 1.0);
  y1 = std::max(y1, y0 + 1.0);

  const double scale = std::clamp(1000.0 / (x1 - x0), 20.0, 80.0);  // px per metre
  const double left = 60.0, top = 50.0, legend_w = 190.0;
  const double plot_w = (x1 - x0) * scale, plot_h = (y1 - y0) * scale;
  const double width = left + plot_w + 20.0 + legend_w, height = top + plot_h + 50.0;
  const auto sx = [&](double x) { return left + (x - x0) * scale; };
  const auto sy = [&](double y) { return top + (y1 - y) * scale; };
  static constexpr std::array<const char*, 10> kColours{"#1f77b4", "#ff7f0e", "#9467bd", "#8c564b",
                                                        "#e377c2", "#17becf", "#bcbd22", "#7f7f7f",
                                                        "#000000", "#393b79"};

  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(2);
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
    << "width=\"" << width << "\" height=\"" << height << "\" viewBox=\"0 0 " << width << ' '
    << height << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << left + plot_w / 2 << "\" y=\"28\" text-anchor=\"middle\" font-size=\"16\">"
    << xml_escape(title) << "</text>\n";

  // Frame, metre ticks and labels (every 2 m when the field is long, to stay legible).
  o << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << plot_w << "\" height=\""
    << plot_h << "\" fill=\"none\" stroke=\"black\"/>\n";
  const int step = (x1 - x0) > 30.0 ? 2 : 1;
  for (int x = static_cast<int>(x0); x <= static_cast<int>(x1); ++x) {
    o << "<line x1=\"" << sx(x) << "\" y1=\"" << top + plot_h << "\" x2=\"" << sx(x) << "\" y2=\""
      << top + plot_h + 5 << "\" stroke=\"black\"/>";
    if (x % step == 0) {
      o << "<text x=\"" << sx(x) << "\" y=\"" << top + plot_h + 18 << "\" text-anchor=\"middle\">"
        << x << "</text>";
    }
    o << '\n';
  }
  for (int y = static_cast<int>(y0); y <= static_cast<int>(y1); ++y) {
    o << "<line x1=\"" << left - 5 << "\" y1=\"" << sy(y) << "\" x2=\"" << left << "\" y2=\""
      << sy(y) << "\" stroke=\"black\"/><text x=\"" << left - 8 << "\" y=\"" << sy(y) + 4
      << "\" text-anchor=\"end\">" << y << "</text>\n";
  }
  o << "<text x=\"" << left + plot_w / 2 << "\" y=\"" << top + plot_h + 38
    << "\" text-anchor=\"middle\">x (m)</text>\n<text x=\"16\" y=\"" << top + plot_h / 2
    << "\" text-anchor=\"middle\" transform=\"rotate(-90 16 " << top + plot_h / 2
    << ")\">y (m)</text>\n";

  const FieldLayout& L = field.layout;
  for (int k = 0; k < L.lane_count(); ++k) {
    // The lane's centre line over its own extent (straight lanes: two points).
    const LaneLine lane = L.lane(k);
    o << "<polyline fill=\"none\" stroke=\"#999999\" stroke-dasharray=\"6 4\" points=\"";
    o << sx(lane.x_start) << ',' << sy(lane.centre.y_at(lane.x_start)) << ' ';
    for (const auto& p : lane.centre.points()) {
      if (p.x > lane.x_start && p.x < lane.x_end) o << sx(p.x) << ',' << sy(p.y) << ' ';
    }
    o << sx(lane.x_end) << ',' << sy(lane.centre.y_at(lane.x_end)) << "\"/>\n";
  }
  for (const Plant& p : field.plants) {
    o << "<circle cx=\"" << sx(p.x) << "\" cy=\"" << sy(p.y) << "\" r=\""
      << std::max(2.0, p.radius * scale) << "\" fill=\""
      << (p.kind == PlantKind::crop ? "#2ca02c" : "#d62728") << "\"/>\n";
  }
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const char* colour = kColours[i % kColours.size()];
    o << "<polyline fill=\"none\" stroke=\"" << colour
      << "\" stroke-width=\"1.5\" stroke-linejoin=\"round\" points=\"";
    // A 20 Hz log moves the robot well under a pixel per sample; points closer than half a pixel
    // to the last one drawn change nothing on screen but made a long run's plot megabytes big.
    constexpr double kMinStepPx = 0.5;
    double last_x = 0.0, last_y = 0.0;
    bool drawn = false;
    const TrajectorySample* pending = nullptr;
    for (const TrajectorySample& s : paths[i].samples) {
      if (!std::isfinite(s.x) || !std::isfinite(s.y)) continue;
      const double px = sx(s.x), py = sy(s.y);
      if (drawn && std::hypot(px - last_x, py - last_y) < kMinStepPx) {
        pending = &s;  // the path's last point is always drawn
        continue;
      }
      o << px << ',' << py << ' ';
      last_x = px;
      last_y = py;
      drawn = true;
      pending = nullptr;
    }
    if (pending) o << sx(pending->x) << ',' << sy(pending->y) << ' ';
    o << "\"/>\n";
    for (const CrushedCrop& c : paths[i].crushed) {
      const double cx = sx(c.x), cy = sy(c.y), d = 5.0;
      o << "<path d=\"M" << cx - d << ' ' << cy - d << "L" << cx + d << ' ' << cy + d << "M"
        << cx - d << ' ' << cy + d << "L" << cx + d << ' ' << cy - d << "\" stroke=\"" << colour
        << "\" stroke-width=\"2.5\"/>\n";
    }
  }

  // Legend.
  const double lx = left + plot_w + 20.0;
  double ly = top + 10.0;
  const auto entry = [&](const std::string& symbol, const std::string& label) {
    o << symbol << "<text x=\"" << lx + 28 << "\" y=\"" << ly + 4 << "\">" << xml_escape(label)
      << "</text>\n";
    ly += 20.0;
  };
  const auto dot = [&](const char* colour) {
    std::ostringstream d;
    d.setf(std::ios::fixed);
    d.precision(2);
    d << "<circle cx=\"" << lx + 10 << "\" cy=\"" << ly << "\" r=\"4\" fill=\"" << colour << "\"/>";
    return d.str();
  };
  const auto line = [&](const char* colour, const char* extra) {
    std::ostringstream d;
    d.setf(std::ios::fixed);
    d.precision(2);
    d << "<line x1=\"" << lx << "\" y1=\"" << ly << "\" x2=\"" << lx + 20 << "\" y2=\"" << ly
      << "\" stroke=\"" << colour << "\" stroke-width=\"2\"" << extra << "/>";
    return d.str();
  };
  entry(dot("#2ca02c"), "crop");
  entry(dot("#d62728"), "weed");
  entry(line("#999999", " stroke-dasharray=\"6 4\""), "lane centre");
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const std::string& label = paths[i].label.empty() ? "path" : paths[i].label;
    entry(line(kColours[i % kColours.size()], ""),
          label + (paths[i].crushed.empty()
                       ? ""
                       : " (" + std::to_string(paths[i].crushed.size()) + " crushed)"));
  }
  {
    std::ostringstream d;
    d.setf(std::ios::fixed);
    d.precision(2);
    d << "<path d=\"M" << lx + 5 << ' ' << ly - 5 << "L" << lx + 15 << ' ' << ly + 5 << "M"
      << lx + 5 << ' ' << ly + 5 << "L" << lx + 15 << ' ' << ly - 5
      << "\" stroke=\"black\" stroke-width=\"2.5\"/>";
    entry(d.str(), "crushed crop");
  }
  o << "</svg>\n";
  return o.str();
}

void write_trajectories_svg(const std::filesystem::path& path, const Field& field,
                            const std::vector<PlotTrajectory>& paths, const std::string& title) {
  write_text(path, trajectories_svg(field, paths, title));
}

void write_trajectory_svg(const std::filesystem::path& path, const Field& field,
                          const std::vector<TrajectorySample>& samples,
                          const std::vector<CrushedCrop>& crushed, const std::string& title) {
  write_trajectories_svg(path, field, {PlotTrajectory{"trajectory", samples, crushed}}, title);
}

}  // namespace engrais::sim
