# Thin adapters between algorithms and topics. An OBJECT library, so that every registration
# object reaches the executables that link it (a static archive would let the linker drop them).
add_library(engrais_components OBJECT
  demo_counter.cpp
  demo_checker.cpp)
target_link_libraries(engrais_components PUBLIC engrais::composition PRIVATE engrais_warnings)
