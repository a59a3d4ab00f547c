# libFuzzer targets for the readers of untrusted input: the config parser (JSON files and
# --set overrides) and the packing/checkpoint file reader. Needs clang; fuzz/run.sh configures
# the whole tree with -fsanitize=address,undefined,fuzzer-no-link, builds these and runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SILODEM_FUZZ=ON needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++, "
                      "or use fuzz/run.sh")
endif()

function(silodem_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE silodem_studies)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer -Wall -Wextra)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

silodem_fuzzer(fuzz_config)
silodem_fuzzer(fuzz_state_file)
silodem_fuzzer(fuzz_checkpoint)

# Writes the seed corpora from real configs, packings and checkpoints.
add_executable(fuzz_seeds make_seeds.cpp)
target_link_libraries(fuzz_seeds PRIVATE silodem_studies)
