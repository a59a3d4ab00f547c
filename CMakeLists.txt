cmake_minimum_required(VERSION 3.18)
project(silodem VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(SILODEM_RENDER "Build the VTK render library and figures" ON)
option(SILODEM_TESTS "Build the GoogleTest tests" ON)
option(SILODEM_FUZZ "Build libFuzzer targets (needs clang)" OFF)
# The engine is built for the machine it runs on (build.sh builds where it runs): AVX2/AVX-512
# and fused multiply-add cut the contact kernel's instructions by a quarter. valgrind does not
# know AVX-512: profile with -DSILODEM_ARCH_FLAGS="-march=x86-64-v3;-ffp-contract=fast".
set(SILODEM_ARCH_FLAGS "-march=native;-ffp-contract=fast;-fno-math-errno" CACHE STRING "Target ISA flags for the engine")

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

add_subdirectory(engine)
add_subdirectory(studies)
if(SILODEM_RENDER)
  add_subdirectory(render)
endif()
add_subdirectory(app)
if(SILODEM_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SILODEM_FUZZ)
  add_subdirectory(fuzz)
endif()
