find_package(GTest REQUIRED)
include(GoogleTest)

function(silodem_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE silodem_studies GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/engine/src)
  # ctest runs tests side by side on 2 cores: threads that spin while waiting would starve each
  # other, so tests wait passively.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
endfunction()

silodem_test(test_engine test_collision.cpp test_friction.cpp test_energy.cpp test_neighbor.cpp
             test_threads.cpp test_statics.cpp test_extra_work.cpp test_team_chooser.cpp
             test_near_skin.cpp test_thread_scratch.cpp test_hot_grains.cpp)
silodem_test(test_fits test_fits.cpp)
silodem_test(test_results test_results.cpp)
silodem_test(test_measurements test_measurements.cpp)
silodem_test(test_config test_config.cpp test_strict_json.cpp test_config_bounds.cpp)
target_compile_definitions(test_config PRIVATE SILODEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")  # docs/config.md
silodem_test(test_stability test_stability.cpp)
silodem_test(test_study test_study.cpp test_replica_lanes.cpp)
silodem_test(test_tradeoff test_tradeoff.cpp)
# The tiny studies' headline numbers against tests/golden/tiny.json.
silodem_test(test_golden test_golden.cpp)
target_compile_definitions(test_golden PRIVATE SILODEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# The engine against LAMMPS (lmp) on the same scene and contact model.
silodem_test(test_lammps test_lammps.cpp)
silodem_test(test_lammps_pour test_lammps_pour.cpp)
target_compile_definitions(test_study PRIVATE SILODEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# Runs the silodem binary from outside (exit codes, checkpoints, resume).
silodem_test(test_cli test_cli.cpp)
target_compile_definitions(test_cli PRIVATE SILODEM_BIN="$<TARGET_FILE:silodem>")
add_dependencies(test_cli silodem)
# Every bad input refused by the binary: the table-driven corpus.
silodem_test(test_bad_inputs test_bad_inputs.cpp)
target_compile_definitions(test_bad_inputs PRIVATE SILODEM_BIN="$<TARGET_FILE:silodem>")
add_dependencies(test_bad_inputs silodem)
if(SILODEM_RENDER)
  add_subdirectory(render)
endif()
