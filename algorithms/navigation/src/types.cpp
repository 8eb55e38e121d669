#include "engrais/navigation/types.hpp"

namespace engrais::navigation {

const char* to_string(TrackStatus s) {
  switch (s) {
    case TrackStatus::Initialising:
      return "initialising";
    case TrackStatus::Tracking:
      return "tracking";
    case TrackStatus::Lost:
      return "lost";
  }
  return "unknown";
}

std::optional<TrackStatus> track_status_named(std::string_view name) {
  for (TrackStatus s : {TrackStatus::Initialising, TrackStatus::Tracking, TrackStatus::Lost})
    if (name == to_string(s)) return s;
  return std::nullopt;
}

}  // namespace engrais::navigation
