# The commit for provenance, taken at every build (see cmake/git_commit.cmake).
set(SILODEM_GIT_COMMIT_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/git_commit.cpp)
add_custom_target(silodem_git_commit
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${SILODEM_GIT_COMMIT_CPP}
                          -P ${CMAKE_SOURCE_DIR}/cmake/git_commit.cmake
                  BYPRODUCTS ${SILODEM_GIT_COMMIT_CPP}
                  VERBATIM)
add_executable(silodem main.cpp commands.cpp compare_command.cpp index_keeper.cpp output_checks.cpp render_input.cpp progress_printer.cpp bench.cpp
               bench_packing.cpp bench_savings.cpp core_round_trip.cpp lammps_commands.cpp ${SILODEM_GIT_COMMIT_CPP})
add_dependencies(silodem silodem_git_commit)
target_include_directories(silodem PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(silodem PRIVATE silodem_studies CLI11::CLI11)
target_compile_definitions(silodem PRIVATE SILODEM_VERSION="${PROJECT_VERSION}"
                           SILODEM_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
target_compile_options(silodem PRIVATE -Wall -Wextra)
if(SILODEM_RENDER)
  target_link_libraries(silodem PRIVATE silodem_render)
  target_compile_definitions(silodem PRIVATE SILODEM_HAVE_RENDER)
  set_target_properties(silodem PROPERTIES ENABLE_EXPORTS ON)
endif()
