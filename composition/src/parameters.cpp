#include "engrais/composition/parameters.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <set>
#include <sstream>

#include "engrais/composition/clock.hpp"
#include "engrais/composition/error.hpp"

namespace engrais::composition {

struct Parameters::State {
  YAML::Node node;
  std::string file;
  std::string where;
  // Files of values set elsewhere, by dotted path from the component's block; shared by children.
  std::shared_ptr<const std::map<std::string, std::string>> value_files;
  std::string path;  // this block's dotted path, "" for the component's block
  mutable std::set<std::string> used;
  mutable std::vector<Parameters> children;
};

namespace {

std::string location(const std::string& file, const YAML::Mark& mark) {
  std::ostringstream out;
  out << file;
  if (!mark.is_null()) out << ':' << mark.line + 1 << ':' << mark.column + 1;
  return out.str();
}

// A parameter name; YAML also allows a list or a map as a key, which names no parameter.
std::string key_text(const std::string& file, const std::string& where, const YAML::Node& key) {
  if (!key.IsScalar()) {
    throw GraphError(location(file, key.Mark()) + ": " + where +
                     ": a parameter name must be a plain name, not a list, a map or null");
  }
  return key.Scalar();
}

template <class T>
std::string_view type_name() {
  if constexpr (std::is_same_v<T, bool>) return "a boolean";
  if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::int64_t>) return "an integer";
  if constexpr (std::is_same_v<T, std::uint64_t>) return "a non-negative integer";
  if constexpr (std::is_same_v<T, double>) return "a number";
  if constexpr (std::is_same_v<T, std::string>) return "a string";
  if constexpr (std::is_same_v<T, std::vector<double>>) return "a list of numbers";
  if constexpr (std::is_same_v<T, std::vector<std::string>>) return "a list of strings";
  return "a value";
}

}  // namespace

Parameters::Parameters() : state_(std::make_shared<State>()) {
  state_->node = YAML::Node(YAML::NodeType::Map);
}

Parameters::Parameters(const YAML::Node& node, std::string file, std::string where)
    : state_(std::make_shared<State>()) {
  state_->file = std::move(file);
  state_->where = std::move(where);
  if (!node || node.IsNull()) {
    state_->node = YAML::Node(YAML::NodeType::Map);
  } else if (!node.IsMap()) {
    throw GraphError(location(state_->file, node.Mark()) + ": " + state_->where +
                     ": parameters must be a map of key: value");
  } else {
    state_->node = node;
  }
}

Parameters::Parameters(const YAML::Node& node, std::string file, std::string where,
                       std::map<std::string, std::string> value_files)
    : Parameters(node, std::move(file), std::move(where)) {
  if (!value_files.empty())
    state_->value_files =
        std::make_shared<const std::map<std::string, std::string>>(std::move(value_files));
}

std::string Parameters::file_of(std::string_view key) const {
  if (!state_->value_files) return state_->file;
  std::string path = state_->path + std::string(key);
  for (;;) {
    if (auto it = state_->value_files->find(path); it != state_->value_files->end())
      return it->second;
    const auto dot = path.rfind('.');
    if (dot == std::string::npos) return state_->file;
    path.resize(dot);
  }
}

Parameters::~Parameters() = default;
Parameters::Parameters(const Parameters&) = default;
Parameters& Parameters::operator=(const Parameters&) = default;

const std::string& Parameters::where() const {
  return state_->where;
}

bool Parameters::has(std::string_view key) const {
  state_->used.insert(std::string(key));
  return static_cast<bool>(state_->node[std::string(key)]);
}

double Parameters::get_seconds(std::string_view key, double fallback, double max_seconds) const {
  const double s = get<double>(key, fallback);
  const double limit = std::min(max_seconds, kMaxDurationSeconds);
  if (!(s > 0.0) || !(s <= limit)) {
    std::ostringstream what;
    what << "must be positive and at most " << limit << " seconds (got " << s << ")";
    fail(key, what.str());
  }
  return s;
}

std::vector<std::string> Parameters::keys() const {
  std::vector<std::string> out;
  for (const auto& kv : state_->node)
    out.push_back(key_text(state_->file, state_->where, kv.first));
  return out;
}

void Parameters::fail(std::string_view key, std::string_view what) const {
  const YAML::Node value = state_->node[std::string(key)];
  const YAML::Mark mark = value ? value.Mark() : state_->node.Mark();
  throw GraphError(location(value ? file_of(key) : state_->file, mark) + ": " + state_->where +
                   ": parameter '" + std::string(key) + "': " + std::string(what));
}

template <class T>
T Parameters::get(std::string_view key, const T& fallback) const {
  state_->used.insert(std::string(key));
  const YAML::Node value = state_->node[std::string(key)];
  if (!value || value.IsNull()) return fallback;
  try {
    if constexpr (std::is_same_v<T, std::uint64_t>) {
      if (value.IsScalar() && !value.Scalar().empty() && value.Scalar()[0] == '-') {
        fail(key, "must be non-negative");
      }
    }
    if constexpr (std::is_same_v<T, std::vector<double>> ||
                  std::is_same_v<T, std::vector<std::string>>) {
      if (!value.IsSequence()) fail(key, std::string("expected ") + std::string(type_name<T>()));
    } else {
      if (!value.IsScalar()) fail(key, std::string("expected ") + std::string(type_name<T>()));
    }
    return value.as<T>();
  } catch (const YAML::Exception&) {
    fail(key, std::string("expected ") + std::string(type_name<T>()) + ", got '" +
                  (value.IsScalar() ? value.Scalar() : std::string("a non-scalar")) + "'");
  }
}

template <class T>
T Parameters::require(std::string_view key) const {
  state_->used.insert(std::string(key));
  if (!state_->node[std::string(key)]) {
    throw GraphError(location(state_->file, state_->node.Mark()) + ": " + state_->where +
                     ": missing required parameter '" + std::string(key) + "'");
  }
  // "gain:" with nothing after it is a null value, which get() would replace by T{} in silence.
  // yaml-cpp places a null at the start of the next line, so the message points at the key.
  if (state_->node[std::string(key)].IsNull()) {
    YAML::Mark mark = state_->node.Mark();
    for (const auto& kv : state_->node) {
      if (kv.first.IsScalar() && kv.first.Scalar() == key) mark = kv.first.Mark();
    }
    throw GraphError(location(state_->file, mark) + ": " + state_->where + ": parameter '" +
                     std::string(key) + "': required, but given no value");
  }
  return get<T>(key, T{});
}

Parameters Parameters::child(std::string_view key) const {
  state_->used.insert(std::string(key));
  const YAML::Node value = state_->node[std::string(key)];
  if (value && !value.IsNull() && !value.IsMap()) fail(key, "expected a map of key: value");
  Parameters sub(value ? value : YAML::Node(YAML::NodeType::Map), file_of(key),
                 state_->where + " > " + std::string(key));
  sub.state_->value_files = state_->value_files;
  sub.state_->path = state_->path + std::string(key) + ".";
  state_->children.push_back(sub);
  return sub;
}

void Parameters::check_all_used() const {
  std::set<std::string> seen;
  for (const auto& kv : state_->node) {
    const auto key = key_text(state_->file, state_->where, kv.first);
    // yaml-cpp keeps both entries of a repeated key; the second would be silently ignored.
    if (!seen.insert(key).second) {
      throw GraphError(location(file_of(key), kv.first.Mark()) + ": " + state_->where +
                       ": parameter '" + key + "' given twice");
    }
    if (!state_->used.count(key)) {
      std::string known;
      for (const auto& k : state_->used) known += (known.empty() ? "" : ", ") + k;
      // A key that a graph overlay added has no position of its own; its value has.
      const YAML::Mark mark = kv.first.Mark().is_null() ? kv.second.Mark() : kv.first.Mark();
      throw GraphError(location(file_of(key), mark) + ": " + state_->where +
                       ": unknown parameter '" + key + "'" +
                       (known.empty() ? std::string(" (this component takes no parameters)")
                                      : " (known: " + known + ")"));
    }
  }
  for (const auto& c : state_->children) c.check_all_used();
}

#define ENGRAIS_PARAMETER_TYPE(T)                                  \
  template T Parameters::get<T>(std::string_view, const T&) const; \
  template T Parameters::require<T>(std::string_view) const;
ENGRAIS_PARAMETER_TYPE(bool)
ENGRAIS_PARAMETER_TYPE(int)
ENGRAIS_PARAMETER_TYPE(std::int64_t)
ENGRAIS_PARAMETER_TYPE(std::uint64_t)
ENGRAIS_PARAMETER_TYPE(double)
ENGRAIS_PARAMETER_TYPE(std::string)
ENGRAIS_PARAMETER_TYPE(std::vector<double>)
ENGRAIS_PARAMETER_TYPE(std::vector<std::string>)
#undef ENGRAIS_PARAMETER_TYPE

}  // namespace engrais::composition
