# silodem_results: the typed results (snapshot, wall run, sweep summary, tradeoff) and their one
# JSON form. Depends on nlohmann_json only, so render can read results without engine/ or the
# rest of studies/: render links this and nothing else of studies.
add_library(silodem_results STATIC
  src/atomic_file.cpp  # also render's: pages and collections are written the same way
  src/json_units.cpp
  src/results/coarse_grained_result.cpp
  src/results/comparison.cpp
  src/results/number_text.cpp
  src/results/paper_comparison.cpp
  src/results/replica_stats.cpp
  src/results/snapshot_result.cpp
  src/results/stress_laws.cpp
  src/results/study_result.cpp
  src/results/tradeoff_quantities.cpp
  src/results/tradeoff_result.cpp
  src/results/wall_run_result.cpp
)
target_include_directories(silodem_results PUBLIC include)
target_link_libraries(silodem_results PUBLIC nlohmann_json::nlohmann_json)
target_compile_options(silodem_results PRIVATE -Wall -Wextra)

add_library(silodem_studies
  src/scenes.cpp
  src/fits.cpp
  src/measurements.cpp
  src/coarse_grain.cpp
  src/grain_stress.cpp
  src/state_file.cpp
  src/checkpoint.cpp
  src/snapshot.cpp
  src/pour.cpp
  src/wall_run.cpp
  src/study.cpp
  src/thread_share.cpp
  src/scene_checks.cpp
  src/tradeoff.cpp
  src/tradeoff_analysis.cpp
  src/tradeoff_probes.cpp
  src/tradeoff_recommendations.cpp
  src/tradeoff_runner.cpp
  src/tradeoff_sweeps.cpp
  src/strict_json.cpp
  src/config_bounds.cpp
  src/config_io.cpp
  src/presets.cpp
  src/config_fields.cpp
  src/config_reference.cpp
  src/lammps_deck.cpp
  src/lammps_dump.cpp
  src/lammps_import.cpp
  src/lammps_input_lines.cpp
  src/lammps_pour.cpp
)
target_include_directories(silodem_studies PUBLIC include PRIVATE src)
find_package(Threads REQUIRED)  # replicas side by side (study.cpp)
target_link_libraries(silodem_studies PUBLIC silodem_results silodem_engine Eigen3::Eigen nlohmann_json::nlohmann_json
                      PRIVATE Threads::Threads)
target_compile_options(silodem_studies PRIVATE -Wall -Wextra)
