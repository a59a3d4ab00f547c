# render_tests: every figure type from small synthetic fixtures, checked by its pixels.
find_package(GTest REQUIRED)
# The tests build a few VTK scenes of their own (sphere, black image, a context view).
find_package(VTK 9 REQUIRED COMPONENTS
  ChartsCore CommonCore FiltersSources InteractionStyle IOXML RenderingContextOpenGL2 RenderingCore
  RenderingOpenGL2 ViewsContext2D)
if(NOT TARGET nlohmann_json::nlohmann_json)
  find_package(nlohmann_json 3 REQUIRED)  # the fixtures write result.json
endif()

add_executable(render_tests
  test_browser.cpp
  test_index.cpp
  test_offscreen.cpp
  test_paraview.cpp
  test_particles.cpp
  test_plots.cpp
  test_study.cpp
  test_tick_labels.cpp
  test_tradeoff.cpp
)
target_link_libraries(render_tests PRIVATE silodem_render silodem_results GTest::gtest_main nlohmann_json::nlohmann_json)
# Unit tests of render/'s internals (tick labels, caption fitting) include its src/.
target_include_directories(render_tests PRIVATE $<TARGET_PROPERTY:silodem_render,SOURCE_DIR>/src)
# The GLEW overrides of silodem_render must be exported from the executable (docs/rendering.md).
set_target_properties(render_tests PROPERTIES ENABLE_EXPORTS ON)
# The tests build VTK scenes themselves (black-image checks), so they need VTK's factories too.
vtk_module_autoinit(TARGETS render_tests MODULES ${VTK_LIBRARIES})
include(GoogleTest)
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS render)
