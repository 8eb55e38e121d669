#pragma once

#include <json/value.h>

#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace engrais::foxglove {

// The robot's outline in its own frame (x forward, y left), drawn with every state.
struct RobotShape {
  double length = 1.1;
  double width = 0.4;
  double track = 0.55;  // wheel centre to wheel centre
  double wheel_radius = 0.22;
  double wheel_width = 0.1;
};

// Turns one message of a graph type into foxglove.SceneEntity objects (JSON encoding). Each
// entity's id is derived from the topic, so the next message on that topic replaces it.
using EntityMaker = std::function<std::vector<Json::Value>(
    const void* message, const std::string& topic, const RobotShape& robot)>;

// The message types drawn in the scene, by graph type name: point sets (the filters' points),
// line sets (every detected line), the row selection (found rows green, predicted yellow, held
// grey, and the fused points), and the navigation state (the lane the FSM follows, its state as
// text, and the robot with its wheels). A new topic type (a lane estimate) is one more entry.
const std::map<std::string_view, EntityMaker>& scene_makers();

// {"deletions": [], "entities": [...]}: one foxglove.SceneUpdate as JSON text.
std::string scene_update(const std::vector<Json::Value>& entities);

// The JSON Schema advertised with the scene channel.
const std::string& scene_update_json_schema();

}  // namespace engrais::foxglove
