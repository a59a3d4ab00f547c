add_executable(silodem main.cpp bench.cpp)
target_link_libraries(silodem PRIVATE silodem_studies)
target_compile_definitions(silodem PRIVATE SILODEM_VERSION="${PROJECT_VERSION}" SILODEM_GIT="${SILODEM_GIT}"
                           SILODEM_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
if(TARGET CLI11::CLI11)
  target_link_libraries(silodem PRIVATE CLI11::CLI11)
endif()
