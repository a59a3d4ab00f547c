add_library(silodem_studies
  src/scenes.cpp
  src/fits.cpp
  src/measurements.cpp
  src/atomic_file.cpp
  src/state_file.cpp
  src/checkpoint.cpp
  src/json_units.cpp
  src/snapshot.cpp
  src/pour.cpp
  src/wall_run.cpp
  src/study.cpp
  src/scene_checks.cpp
  src/tradeoff.cpp
  src/strict_json.cpp
  src/config_bounds.cpp
)
foreach(f config_io presets)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${f}.cpp)
    target_sources(silodem_studies PRIVATE src/${f}.cpp)
  endif()
endforeach()
target_include_directories(silodem_studies PUBLIC include PRIVATE src)
target_link_libraries(silodem_studies PUBLIC silodem_engine Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_options(silodem_studies PRIVATE -Wall -Wextra)
