#include "engrais/sim/scripted_driver.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string_view>
#include "csv_text.hpp"

namespace engrais::sim {
namespace {

using detail::trim;

}  // namespace

ScriptedDriver ScriptedDriver::constant(WheelSpeeds speeds) {
  ScriptedDriver d;
  d.commands_.push_back({-std::numeric_limits<double>::infinity(), speeds});
  return d;
}

ScriptedDriver ScriptedDriver::from_commands(std::vector<TimedCommand> commands) {
  for (std::size_t i = 1; i < commands.size(); ++i) {
    if (!(commands[i].t > commands[i - 1].t)) {
      throw std::invalid_argument("ScriptedDriver: command " + std::to_string(i) +
                                  " is not later than the previous one");
    }
  }
  ScriptedDriver d;
  d.commands_ = std::move(commands);
  return d;
}

ScriptedDriver ScriptedDriver::from_csv(std::istream& in, const std::string& source) {
  const auto fail = [&](std::size_t line, const std::string& what) {
    throw std::runtime_error(source + ":" + std::to_string(line) + ": " + what);
  };
  std::string line;
  std::size_t line_no = 1;
  if (!std::getline(in, line)) fail(1, "empty file (expected header t,left,right)");
  if (trim(detail::strip_utf8_bom(line)) != "t,left,right") fail(1, "header must be t,left,right");
  std::vector<TimedCommand> commands;
  while (std::getline(in, line)) {
    ++line_no;
    std::string_view rest = trim(line);
    if (rest.empty()) continue;
    double v[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      const std::size_t comma = rest.find(',');
      if ((k < 2) == (comma == std::string_view::npos)) fail(line_no, "expected 3 fields");
      const std::string_view cell = trim(rest.substr(0, comma));
      const auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v[k]);
      if (cell.empty() || ec != std::errc{} || ptr != cell.data() + cell.size() ||
          !std::isfinite(v[k])) {
        fail(line_no, "'" + std::string(cell) + "' is not a number");
      }
      rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
    }
    if (!commands.empty() && !(v[0] > commands.back().t)) {
      fail(line_no, "t must increase strictly");
    }
    commands.push_back({v[0], {v[1], v[2]}});
  }
  ScriptedDriver d;
  d.commands_ = std::move(commands);
  return d;
}

ScriptedDriver ScriptedDriver::from_csv_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ":0: cannot open command file");
  return from_csv(in, path.string());
}

WheelSpeeds ScriptedDriver::command_at(double t) const {
  const auto it = std::upper_bound(commands_.begin(), commands_.end(), t,
                                   [](double time, const TimedCommand& c) { return time < c.t; });
  if (it == commands_.begin()) return {};
  return std::prev(it)->speeds;
}

}  // namespace engrais::sim
