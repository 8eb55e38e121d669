// The recordings' ROS 2 message definitions against idl/: every struct the IDL declares has a
// definition with the same fields, in the same order, of the corresponding types. A decoder
// reading a recording with a definition that lacks trailing fields still decodes the leading
// ones, so only a field-by-field comparison notices the drift. The definitions are written from
// the IDL at build time by a second, independent reading (idl/cmake/ros2_definitions.cmake):
// this one checks that reading.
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
      {"int32", "int32"},          {"uint32", "uint32"},   {"uint8", "uint8"},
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

struct IdlFile {
  std::map<std::string, std::vector<Field>> structs;  // "pkg/msg/Type" -> its fields
  // "pkg/msg/Type" -> the constants of its module Type_Constants, as "uint8 NAME=value"
  std::map<std::string, std::vector<std::string>> constants;
};

// Every struct and constant of every idl/*.idl file.
IdlFile idl_files() {
  IdlFile out;
  const std::regex module(R"(^\s*module\s+(\w+)\s*\{)");
  const std::regex open_constants(R"(^\s*module\s+(\w+)_Constants\s*\{)");
  const std::regex constant(R"(^\s*const\s+(\w+)\s+(\w+)\s*=\s*(\w+)\s*;)");
  const std::regex open_struct(R"(^\s*struct\s+(\w+)\s*\{)");
  const std::regex member(R"(^\s*(.+?)\s+(\w+)\s*;)");
  for (const auto& entry : std::filesystem::directory_iterator(ENGRAIS_SOURCE_TREE "/idl")) {
    if (entry.path().extension() != ".idl") continue;
    std::ifstream in(entry.path());
    std::string line, package, current, constants_of;
    while (std::getline(in, line)) {
      line = line.substr(0, line.find("//"));
      std::smatch m;
      if (package.empty() && std::regex_search(line, m, module)) {
        package = m[1];
      } else if (std::regex_search(line, m, open_constants)) {
        constants_of = package + "/msg/" + std::string(m[1]);
      } else if (!constants_of.empty() && std::regex_search(line, m, constant)) {
        out.constants[constants_of].push_back(ros_type(m[1], package) + " " + std::string(m[2]) +
                                              "=" + std::string(m[3]));
      } else if (!constants_of.empty() && line.find("};") != std::string::npos) {
        constants_of.clear();
      } else if (std::regex_search(line, m, open_struct)) {
        current = package + "/msg/" + std::string(m[1]);
        out.structs[current];
      } else if (!current.empty() && line.find("};") != std::string::npos) {
        current.clear();
      } else if (!current.empty() && std::regex_search(line, m, member)) {
        out.structs[current].push_back({ros_type(m[1], package), m[2]});
      }
    }
  }
  return out;
}

// The fields of the type's own section (before the first "=====" line of used types), and its
// constants ("byte OK=0", "uint8 FORWARD=4"), which are no fields of the CDR layout.
struct Definition {
  std::vector<Field> fields;
  std::vector<std::string> constants;
};

Definition definition_of(const std::string& type_name) {
  std::istringstream text(engrais::recording::ros2_message_definition(type_name));
  Definition d;
  std::string line;
  while (std::getline(text, line) && line.rfind("====", 0) != 0) {
    std::istringstream words(line);
    Field f;
    if (!(words >> f.type >> f.name)) continue;
    if (f.type == "byte") f.type = "uint8";  // ROS 2's alias of octet
    if (f.name.find('=') == std::string::npos) {
      d.fields.push_back(f);
    } else {
      d.constants.push_back(f.type + " " + f.name);
    }
  }
  return d;
}

TEST(Ros2Definitions, EveryIdlStructHasTheSameFieldsInItsDefinition) {
  const auto structs = idl_files().structs;
  ASSERT_GE(structs.size(), 15u) << "idl/ not parsed";
  ASSERT_TRUE(structs.count("engrais_msgs/msg/RowSelection"));
  for (const auto& [name, fields] : structs) {
    SCOPED_TRACE(name);
    ASSERT_FALSE(fields.empty());
    std::vector<Field> defined;
    ASSERT_NO_THROW(defined = definition_of(name).fields);
    ASSERT_EQ(defined.size(), fields.size());
    for (std::size_t i = 0; i < fields.size(); ++i) {
      EXPECT_EQ(defined[i].name, fields[i].name) << "field " << i;
      EXPECT_EQ(defined[i].type, fields[i].type) << fields[i].name;
    }
  }
}

// A state, status, mode or level is an integer whose names ROS 2 tools and Foxglove read from the
// definition's constants: those are the IDL's Type_Constants, name for name and value for value.
TEST(Ros2Definitions, EveryIdlConstantIsInItsTypesDefinition) {
  const auto constants = idl_files().constants;
  ASSERT_TRUE(constants.count("engrais_msgs/msg/NavState")) << "no NavState_Constants in idl/";
  ASSERT_TRUE(constants.count("diagnostic_msgs/msg/DiagnosticStatus"));
  for (const auto& [name, expected] : constants) {
    SCOPED_TRACE(name);
    std::vector<std::string> defined;
    ASSERT_NO_THROW(defined = definition_of(name).constants);
    EXPECT_EQ(defined, expected);
  }
}

}  // namespace
