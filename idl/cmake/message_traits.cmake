# Writes the traits header of one IDL file (cmake -DIDL=path -DOUT=path -P message_traits.cmake):
# includes of fastddsgen's C++ for the file and one MessageTraits specialisation per struct of
# its `module pkg { module msg { ... } }`, named "pkg/msg/Struct" as ROS 2 names types. Run at
# build time by idl/CMakeLists.txt, so that an IDL file's types are declared by the file alone.
# The reading is line-based: one package per file, `struct Name {` on one line, as in idl/.
file(READ "${IDL}" text)
get_filename_component(base "${IDL}" NAME_WE)
string(REGEX REPLACE "//[^\n]*" "" text "${text}")
string(REGEX MATCH "module[ \t\n]+([A-Za-z0-9_]+)" package_match "${text}")
if(NOT package_match)
  message(FATAL_ERROR "${IDL}: no module declares the package")
endif()
set(package "${CMAKE_MATCH_1}")
string(REGEX MATCHALL "struct[ \t\n]+[A-Za-z0-9_]+[ \t\n]*\\{" struct_matches "${text}")
set(traits "")
foreach(match IN LISTS struct_matches)
  string(REGEX REPLACE "struct[ \t\n]+([A-Za-z0-9_]+).*" "\\1" struct "${match}")
  string(APPEND traits
         "ENGRAIS_MESSAGE_TRAITS(${package}::msg::${struct}, \"${package}/msg/${struct}\");\n")
endforeach()
set(content "// Generated from idl/${base}.idl at build time by idl/cmake/message_traits.cmake.
#pragma once

#include \"${base}.h\"
#include \"${base}PubSubTypes.h\"
#include \"engrais/msgs/message_traits.hpp\"

namespace engrais::msgs {

${traits}
}  // namespace engrais::msgs
")
file(WRITE "${OUT}" "${content}")
