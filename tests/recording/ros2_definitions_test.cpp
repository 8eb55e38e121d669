// The recordings' ROS 2 message definitions against idl/: every struct the IDL declares has a
// definition with the same fields, in the same order, of the corresponding types. A decoder
// reading a recording with a definition that lacks trailing fields still decodes the leading
// ones, so only a field-by-field comparison notices the drift.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "engrais/recording/ros2_definitions.hpp"

namespace {

struct Field {
  std::string type, name;
  bool operator==(const Field&) const = default;
};

// "std_msgs::msg::Header" -> "std_msgs/Header"; IDL primitive types -> their ROS 2 names.
std::string ros_type(std::string idl, const std::string& package) {
  static const std::map<std::string, std::string> primitives = {
      {"double", "float64"},       {"float", "float32"},   {"boolean", "bool"},
      {"octet", "uint8"},          {"string", "string"},   {"long", "int32"},
      {"unsigned long", "uint32"}, {"long long", "int64"}, {"unsigned long long", "uint64"},
      {"int32", "int32"},          {"uint32", "uint32"},
  };
  std::string suffix;
  static const std::regex sequence(R"(sequence<\s*(.+?)\s*>)");
  std::smatch m;
  if (std::regex_match(idl, m, sequence)) {
    idl = m[1];
    suffix = "[]";
  }
  if (const auto it = primitives.find(idl); it != primitives.end()) return it->second + suffix;
  static const std::regex scoped(R"((\w+)::msg::(\w+))");
  if (std::regex_match(idl, m, scoped)) return std::string(m[1]) + "/" + std::string(m[2]) + suffix;
  return package + "/" + idl + suffix;  // a type of the same module
}

// Every struct of every idl/*.idl file: "pkg/msg/Type" -> its fields.
std::map<std::string, std::vector<Field>> idl_structs() {
  std::map<std::string, std::vector<Field>> out;
  const std::regex module(R"(^\s*module\s+(\w+)\s*\{)");
  const std::regex open_struct(R"(^\s*struct\s+(\w+)\s*\{)");
  const std::regex member(R"(^\s*(.+?)\s+(\w+)\s*;)");
  for (const auto& entry : std::filesystem::directory_iterator(ENGRAIS_SOURCE_TREE "/idl")) {
    if (entry.path().extension() != ".idl") continue;
    std::ifstream in(entry.path());
    std::string line, package, current;
    while (std::getline(in, line)) {
      line = line.substr(0, line.find("//"));
      std::smatch m;
      if (package.empty() && std::regex_search(line, m, module)) {
        package = m[1];
      } else if (std::regex_search(line, m, open_struct)) {
        current = package + "/msg/" + std::string(m[1]);
        out[current];
      } else if (!current.empty() && line.find("};") != std::string::npos) {
        current.clear();
      } else if (!current.empty() && std::regex_search(line, m, member)) {
        out[current].push_back({ros_type(m[1], package), m[2]});
      }
    }
  }
  return out;
}

// The fields of the type's own section (before the first "=====" line of used types).
std::vector<Field> definition_fields(const std::string& type_name) {
  std::istringstream text(engrais::recording::ros2_message_definition(type_name));
  std::vector<Field> fields;
  std::string line;
  while (std::getline(text, line) && line.rfind("====", 0) != 0) {
    std::istringstream words(line);
    Field f;
    // Constants ("byte OK=0") are not fields of the CDR layout.
    if (words >> f.type >> f.name && f.name.find('=') == std::string::npos) {
      if (f.type == "byte") f.type = "uint8";  // ROS 2's alias of octet
      fields.push_back(f);
    }
  }
  return fields;
}

TEST(Ros2Definitions, EveryIdlStructHasTheSameFieldsInItsDefinition) {
  const auto structs = idl_structs();
  ASSERT_GE(structs.size(), 15u) << "idl/ not parsed";
  ASSERT_TRUE(structs.count("engrais_msgs/msg/RowSelection"));
  for (const auto& [name, fields] : structs) {
    SCOPED_TRACE(name);
    ASSERT_FALSE(fields.empty());
    std::vector<Field> defined;
    ASSERT_NO_THROW(defined = definition_fields(name));
    ASSERT_EQ(defined.size(), fields.size());
    for (std::size_t i = 0; i < fields.size(); ++i) {
      EXPECT_EQ(defined[i].name, fields[i].name) << "field " << i;
      EXPECT_EQ(defined[i].type, fields[i].type) << fields[i].name;
    }
  }
}

}  // namespace
