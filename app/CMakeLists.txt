add_executable(silodem main.cpp commands.cpp compare_command.cpp index_keeper.cpp output_checks.cpp render_input.cpp progress_printer.cpp bench.cpp
               bench_packing.cpp bench_savings.cpp lammps_commands.cpp)
target_link_libraries(silodem PRIVATE silodem_studies CLI11::CLI11)
target_compile_definitions(silodem PRIVATE SILODEM_VERSION="${PROJECT_VERSION}" SILODEM_GIT="${SILODEM_GIT}"
                           SILODEM_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
target_compile_options(silodem PRIVATE -Wall -Wextra)
if(SILODEM_RENDER)
  target_link_libraries(silodem PRIVATE silodem_render)
  target_compile_definitions(silodem PRIVATE SILODEM_HAVE_RENDER)
  set_target_properties(silodem PROPERTIES ENABLE_EXPORTS ON)
endif()
