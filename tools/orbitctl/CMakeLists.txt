# orbitctl: the commissioning and offline-analysis CLI (docs/orbitctl.md).
# orbitctl_lib holds everything but main() so the tests link the same code the tool runs.
add_library(orbitctl_lib STATIC
  analyze_command.cpp
  calibrate_command.cpp
  calibration_output.cpp
  cli.cpp
  config_file.cpp
  csv_reader.cpp
  features_json.cpp
  features_table.cpp
  frame_builder.cpp
  input_file.cpp
  reference_matrix.cpp
  text_number.cpp
)
target_include_directories(orbitctl_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Core is PUBLIC: the library's headers expose core types (Frame, Features, AnalysisConfig);
# nlohmann_json likewise (features_to_json returns a json). CLI11 stays an implementation detail.
target_link_libraries(orbitctl_lib
  PUBLIC orbitmon::core nlohmann_json::nlohmann_json
  PRIVATE CLI11::CLI11 orbitmon_warnings)
target_compile_definitions(orbitctl_lib PRIVATE ORBITCTL_VERSION="${PROJECT_VERSION}")

add_executable(orbitctl main.cpp)
target_link_libraries(orbitctl PRIVATE orbitctl_lib orbitmon::core orbitmon_warnings)
