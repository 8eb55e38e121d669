// Topic names and namespaces in a graph file, as ROS 2 has them: a name is segments of letters,
// digits and underscores, none starting with a digit, joined by '/'; one starting with '/' is
// absolute, any other is relative to the namespace of the component that uses it.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace engrais::composition::graph_names {

// What is wrong with `name` as a topic name, or empty when nothing is.
std::string topic_name_problem(const std::string& name);

// The value of a `namespace:` key (`node`) joined to the namespace it is given in (`outer`, "" for
// the root or "/a/b"): a relative namespace lies inside `outer`, an absolute one is itself. The
// result is "" or "/a/b". A bad name is a located GraphError.
std::string nested_namespace(const std::string& file, const YAML::Node& node,
                             const std::string& outer);

// A topic name read from `node` resolved in `topic_namespace` ("" or "/a/b"): a relative name
// becomes "NAMESPACE/NAME", an absolute one stays as it is. A bad name is a located GraphError
// that calls the name `what` ("remap target").
std::string resolved_topic(const std::string& file, const YAML::Node& node, const std::string& what,
                           const std::string& topic_namespace);

}  // namespace engrais::composition::graph_names
