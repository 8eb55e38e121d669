// The graph loader's parts, each in a file of its own: the graph file and its overlays
// (graph_loader.cpp), the files it includes (graph_include.cpp) and its robot section
// (graph_robot.cpp).
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "engrais/composition/graph.hpp"

namespace engrais::composition::graph_parts {

// The files being loaded, outermost first, each by its canonical path: a file that one of them
// extends or includes again is a loop.
using Chain = std::vector<std::string>;

struct ReferencedFile {
  std::string label;  // the path as messages name it (relative to the referring file's folder)
  std::string key;    // canonical, for the chain
  std::string text;
};

// The file that `node` (the value of `key`, "extends" or "include", in `file`) names, relative to
// `file`'s folder; a loop or a chain deeper than a few files is an error at `node`.
ReferencedFile read_referenced(const std::string& file, const YAML::Node& node,
                               const std::string& key, const Chain& chain);

// A graph file's text as YAML: UTF-8, and a syntax error located.
YAML::Node load_yaml(const std::string& text, const std::string& file);

// The `topics` section; `may_replace`: an entry replaces one already in `g` (an overlay's).
void parse_topics(const std::string& file, const YAML::Node& topics, GraphSpec& g,
                  bool may_replace);

// What a `components` list is read in: the topics that the file declares itself (which an
// included file's declaration of the same topic does not replace), the files being loaded, and
// whether the file is included (its components take their host from the include), and the
// namespace its components are in ("" for the root, or "/a/b").
struct ListContext {
  const std::set<std::string>& own_topics;
  Chain& chain;
  bool included = false;
  std::string topic_namespace;
};

// Appends a `components` list's components and included files to `g`.
void append_components(const std::string& file, const YAML::Node& components, GraphSpec& g,
                       ListContext context);

// Reads a component's `remap` map (port: topic) into `c`, each topic resolved in the component's
// namespace; `may_replace`: a port already remapped takes the new topic (an include's override).
void parse_remaps(const std::string& file, const YAML::Node& remap, ComponentSpec& c,
                  bool may_replace);

// An `include:` item of a components list (graph_include.cpp).
void append_include(const std::string& file, const YAML::Node& item, GraphSpec& g,
                    ListContext context);

// `parameters: {component: {key: value}}` merged into the components of `g` that it names, every
// value recorded with `file` (an overlay's and an include's overrides); `whose` names where the
// components are looked for in messages ("the base graph", "navigation.yaml").
void override_parameters(const std::string& file, const YAML::Node& parameters, GraphSpec& g,
                         const std::string& whose);

// The robot section as read (graph_robot.cpp): each value by dotted path ("lidars.front.x"), with
// the file that gave it and that file's text (from which each component gets a node of its own).
struct RobotLeaf {
  std::string file;
  std::shared_ptr<const std::string> text;
};
using RobotSection = std::map<std::string, RobotLeaf>;

// Reads a `robot:` section of `file` (whose text is `text`) into `into`: its values replace
// those already there (an overlay's replace its base's).
void parse_robot(const std::string& file, const YAML::Node& robot,
                 const std::shared_ptr<const std::string>& text, RobotSection& into, Chain& chain);

// Fills the keys that the components' types take from the robot section (robot_values.hpp)
// where their blocks do not give them, each recorded with the file of its value.
void fill_robot_values(const RobotSection& robot, GraphSpec& g);

// "a, b, c" of the graph's component names.
std::string component_names(const GraphSpec& g);

}  // namespace engrais::composition::graph_parts
