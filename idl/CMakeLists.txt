# Message types: fastddsgen turns each IDL file into C++ classes and Fast DDS type supports at
# build time (its output embeds Java object hashes, so it is never committed), and
# cmake/message_traits.cmake writes the file's traits header, engrais/msgs/<file>.hpp, which a
# component includes for the types it uses. Every idl/*.idl is built: a new message package is
# one new file here, and no list in C++ or CMake names it (CONFIGURE_DEPENDS re-globs when a file
# is added).
file(GLOB idl_paths CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.idl)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(traits_script ${CMAKE_CURRENT_SOURCE_DIR}/cmake/message_traits.cmake)
set(gen_sources)
set(gen_headers)
foreach(idl_path IN LISTS idl_paths)
  get_filename_component(idl ${idl_path} NAME_WE)
  set(outputs ${gen_dir}/${idl}.cxx ${gen_dir}/${idl}.h ${gen_dir}/${idl}PubSubTypes.cxx ${gen_dir}/${idl}PubSubTypes.h)
  # -typeros2 names the types pkg::msg::dds_::Type_, as ROS 2 tools expect on the wire.
  # Every IDL file is a dependency: a file's generated code includes that of the files it includes.
  add_custom_command(OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
    COMMAND ${FASTDDSGEN} -replace -typeros2 -d ${gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${idl_path}
    DEPENDS ${idl_paths}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    COMMENT "fastddsgen ${idl}.idl" VERBATIM)
  set(traits_header ${gen_dir}/engrais/msgs/${idl}.hpp)
  add_custom_command(OUTPUT ${traits_header}
    COMMAND ${CMAKE_COMMAND} -DIDL=${idl_path} -DOUT=${traits_header} -P ${traits_script}
    DEPENDS ${idl_path} ${traits_script}
    COMMENT "message traits of ${idl}.idl" VERBATIM)
  list(APPEND gen_sources ${gen_dir}/${idl}.cxx ${gen_dir}/${idl}PubSubTypes.cxx)
  list(APPEND gen_headers ${traits_header})
endforeach()

# The ROS 2 message definitions of every type (the schemas of recordings and of the live view),
# included by recording/src/ros2_definitions.cpp.
set(ros2_script ${CMAKE_CURRENT_SOURCE_DIR}/cmake/ros2_definitions.cmake)
set(ros2_definitions ${gen_dir}/engrais/msgs/ros2_definitions.inc)
string(REPLACE ";" "|" idl_arg "${idl_paths}")
add_custom_command(OUTPUT ${ros2_definitions}
  COMMAND ${CMAKE_COMMAND} -DIDLS=${idl_arg} -DOUT=${ros2_definitions} -P ${ros2_script}
  DEPENDS ${idl_paths} ${ros2_script}
  COMMENT "ROS 2 message definitions of idl/*.idl" VERBATIM)
list(APPEND gen_headers ${ros2_definitions})

add_library(engrais_msgs STATIC ${gen_sources} ${gen_headers})
add_library(engrais::msgs ALIAS engrais_msgs)
# Generated code is not ours to keep warning-clean; its headers are included as system headers.
target_include_directories(engrais_msgs SYSTEM PUBLIC ${gen_dir})
target_include_directories(engrais_msgs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(engrais_msgs PUBLIC fastrtps fastcdr)
