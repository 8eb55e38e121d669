// Open-loop wheel commands for tests and benchmarks: constant speeds or a replayed CSV.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "engrais/sim/robot.hpp"

namespace engrais::sim {

struct TimedCommand {
  double t = 0.0;
  WheelSpeeds speeds;
};

class ScriptedDriver {
 public:
  static ScriptedDriver constant(WheelSpeeds speeds);
  // CSV with header `t,left,right`, t strictly increasing. Errors name source:line.
  static ScriptedDriver from_csv(std::istream& in, const std::string& source);
  static ScriptedDriver from_csv_file(const std::filesystem::path& path);
  // Commands must be in strictly increasing time; throws std::invalid_argument otherwise.
  static ScriptedDriver from_commands(std::vector<TimedCommand> commands);

  // Zero-order hold: the latest command with t_i <= t; zero before the first one.
  WheelSpeeds command_at(double t) const;
  const std::vector<TimedCommand>& commands() const { return commands_; }

 private:
  std::vector<TimedCommand> commands_;
};

}  // namespace engrais::sim
