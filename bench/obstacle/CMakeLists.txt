# A measurement, not a benchmark: what the corridor check makes of the fields' plants (README in
# corridor_survey.cpp).
add_executable(corridor_survey corridor_survey.cpp)
target_link_libraries(corridor_survey PRIVATE engrais::sim engrais::obstacle engrais_warnings)
target_compile_definitions(corridor_survey PRIVATE
  ENGRAIS_FIELDS_DIR="${ENGRAIS_SOURCE_DIR}/launch_cfg/fields")
