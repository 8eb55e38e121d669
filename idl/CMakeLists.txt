# Message types: fastddsgen turns each IDL file into C++ classes and Fast DDS type supports at
# build time (its output embeds Java object hashes, so it is never committed).
set(ENGRAIS_IDL_FILES builtin_interfaces std_msgs geometry_msgs sensor_msgs diagnostic_msgs
    engrais_msgs)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(gen_sources)
set(idl_paths)
foreach(idl IN LISTS ENGRAIS_IDL_FILES)
  list(APPEND idl_paths ${CMAKE_CURRENT_SOURCE_DIR}/${idl}.idl)
endforeach()
foreach(idl IN LISTS ENGRAIS_IDL_FILES)
  set(outputs ${gen_dir}/${idl}.cxx ${gen_dir}/${idl}.h ${gen_dir}/${idl}PubSubTypes.cxx ${gen_dir}/${idl}PubSubTypes.h)
  # -typeros2 names the types pkg::msg::dds_::Type_, as ROS 2 tools expect on the wire.
  add_custom_command(OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
    COMMAND ${FASTDDSGEN} -replace -typeros2 -d ${gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${idl}.idl
    DEPENDS ${idl_paths}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    COMMENT "fastddsgen ${idl}.idl" VERBATIM)
  list(APPEND gen_sources ${gen_dir}/${idl}.cxx ${gen_dir}/${idl}PubSubTypes.cxx)
endforeach()

add_library(engrais_msgs STATIC ${gen_sources})
add_library(engrais::msgs ALIAS engrais_msgs)
# Generated code is not ours to keep warning-clean; its headers are included as system headers.
target_include_directories(engrais_msgs SYSTEM PUBLIC ${gen_dir})
target_include_directories(engrais_msgs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(engrais_msgs PUBLIC fastrtps fastcdr)
