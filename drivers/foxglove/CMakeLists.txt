# The live view: a Foxglove WebSocket (v1) server on Boost.Beast, the scene drawn from Engrais's
# messages (plain library), and the FoxgloveBridge component.
# PCL's dependencies may have defined the target already.
if(NOT TARGET JsonCpp::JsonCpp)
  find_package(jsoncpp REQUIRED)
endif()
add_library(engrais_foxglove STATIC src/server.cpp src/scene.cpp)
add_library(engrais::foxglove ALIAS engrais_foxglove)
target_include_directories(engrais_foxglove PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The scene names navigation states and statuses as the navigation library does.
target_link_libraries(engrais_foxglove PUBLIC JsonCpp::JsonCpp engrais::msgs
                      PRIVATE engrais_components_support engrais::navigation Boost::boost
                              Threads::Threads engrais_warnings)

add_library(engrais_driver_foxglove OBJECT foxglove_bridge_component.cpp)
target_link_libraries(engrais_driver_foxglove PUBLIC engrais::composition engrais::recording
                      engrais_components_support
                      engrais::foxglove PRIVATE engrais_warnings)
target_link_libraries(engrais_drivers INTERFACE engrais_driver_foxglove
                      $<TARGET_OBJECTS:engrais_driver_foxglove>)
