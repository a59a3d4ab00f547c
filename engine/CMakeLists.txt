add_library(silodem_engine
  src/simulation.cpp
  src/neighbor_list.cpp
  src/spatial_order.cpp
  src/force_blocks.cpp
  src/free_cores.cpp
)
target_include_directories(silodem_engine PUBLIC include PRIVATE src)
target_link_libraries(silodem_engine PUBLIC OpenMP::OpenMP_CXX)
target_compile_options(silodem_engine PRIVATE ${SILODEM_ARCH_FLAGS} -Wall -Wextra)
