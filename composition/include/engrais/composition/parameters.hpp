#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace YAML {
class Node;
}

namespace engrais::composition {

// A component's parameter block from the graph file. Every key a component reads is marked used;
// after construction the host calls check_all_used(), so a misspelt key is an error naming its file
// and line instead of a silently ignored setting. Supported types: bool, int, std::int64_t,
// std::uint64_t, double, std::string, std::vector<double>, std::vector<std::string>.
class Parameters {
 public:
  Parameters();  // an empty block
  // `where` names the block in messages, e.g. "graph.yaml: component 'filter_front'".
  Parameters(const YAML::Node& node, std::string file, std::string where);
  // As above, with values that came from other files (a graph overlay's), by dotted path
  // ("fsm.lanes"); a path also covers the values nested under it.
  Parameters(const YAML::Node& node, std::string file, std::string where,
             std::map<std::string, std::string> value_files);
  ~Parameters();
  Parameters(const Parameters&);
  Parameters& operator=(const Parameters&);

  template <class T>
  T get(std::string_view key, const T& fallback) const;
  template <class T>
  T require(std::string_view key) const;
  bool has(std::string_view key) const;
  // A duration in seconds: positive, finite and at most `max_seconds` (and never more than the
  // graph clock can add to its time), or a GraphError at the key.
  double get_seconds(std::string_view key, double fallback, double max_seconds = 1e9) const;

  // A nested block ("lidars: {front: {...}}"); an absent key gives an empty block.
  Parameters child(std::string_view key) const;
  std::vector<std::string> keys() const;

  // Throws a GraphError "file:line:col: <where>: parameter 'key': <what>".
  [[noreturn]] void fail(std::string_view key, std::string_view what) const;
  // Helper for range checks: fail(key, what) unless ok.
  void check(bool ok, std::string_view key, std::string_view what) const {
    if (!ok) fail(key, what);
  }

  void check_all_used() const;
  const std::string& where() const;

 private:
  std::string file_of(std::string_view key) const;  // the file that set this key's value

  struct State;
  std::shared_ptr<State> state_;
};

}  // namespace engrais::composition
