# MCAP recordings in the ROS 2 profile: writer, reader, the graph-side recorder and replayer.
find_package(ZLIB REQUIRED)  # CRC32 of chunks, data and summary sections
add_library(engrais_recording STATIC
  src/mcap_writer.cpp
  src/mcap_reader.cpp
  src/ros2_definitions.cpp
  src/cdr_codec.cpp
  src/topic_recorder.cpp
  src/replayer.cpp
  src/record_replay.cpp)
add_library(engrais::recording ALIAS engrais_recording)
target_include_directories(engrais_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(engrais_recording PUBLIC engrais::composition PRIVATE ZLIB::ZLIB engrais_warnings)
