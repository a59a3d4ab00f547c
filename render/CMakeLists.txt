# silodem_render: figures and report.html from saved study results (result.json + CSVs),
# drawn off-screen with VTK on Mesa's OSMesa. Reads files only: of studies/ it uses the typed
# results (silodem_results) and nothing else; no engine/ headers.
# How the off-screen route works and why each piece below is needed: docs/rendering.md.

find_package(VTK 9 REQUIRED COMPONENTS
  CommonColor CommonCore CommonDataModel CommonExecutionModel
  ChartsCore
  IOImage
  IOXML                     # the ParaView files (vtkXMLPolyDataWriter)
  ImagingCore               # vtkImageShrink3D (supersampling)
  InteractionStyle          # else vtkContextView warns
  RenderingAnnotation
  RenderingContext2D
  RenderingContextOpenGL2   # the vtkContextDevice2D override for charts
  RenderingCore
  RenderingFreeType         # text
  RenderingOpenGL2
  ViewsContext2D)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
if(NOT TARGET nlohmann_json::nlohmann_json)
  find_package(nlohmann_json 3 REQUIRED)
endif()

add_library(silodem_render STATIC
  src/chart_dashes.cpp
  src/chart_figure.cpp
  src/chart_ticks.cpp
  src/colour.cpp
  src/compare_renderer.cpp
  src/gl_overrides.c
  src/histogram_figure.cpp
  src/image_check.cpp
  src/image_map_figure.cpp
  src/line_plot_figure.cpp
  src/number_text.cpp
  src/offscreen_context.cpp
  src/output_index.cpp
  src/panel_captions.cpp
  src/paraview_files.cpp
  src/pareto_figure.cpp
  src/particle_figure.cpp
  src/png_output.cpp
  src/report_html.cpp
  src/snapshot_csv.cpp
  src/study_figure_text.cpp
  src/study_field_figures.cpp
  src/study_paraview_files.cpp
  src/study_particle_figures.cpp
  src/study_renderer.cpp
  src/study_report.cpp
  src/study_series_figures.cpp
  src/study_stress_figures.cpp
  src/study_sweep_figures.cpp
  src/study_result.cpp
  src/text_file.cpp
  src/text_style.cpp
  src/tradeoff_result.cpp
  src/tradeoff_study.cpp
)
target_include_directories(silodem_render PUBLIC include PRIVATE src)
# OSMesa comes first on purpose: VTK's direct gl* calls must bind to OSMesa, not to libGL
# (which VTK::opengl brings in next). With libGL first every image is black.
target_link_libraries(silodem_render
  PUBLIC PkgConfig::OSMESA ${VTK_LIBRARIES}
  PUBLIC silodem_results
  PRIVATE nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_compile_options(silodem_render PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra>)
# Registers VTK's factory overrides (OpenGL2 classes, the 2D context device) from these sources;
# without it a static library fails at run time ("no override found for vtkContextDevice2D").
vtk_module_autoinit(TARGETS silodem_render MODULES ${VTK_LIBRARIES})

# The GLEW overrides in gl_overrides.c must be exported by the executable. Executables that link
# silodem_render get the two symbols exported here; marking them ENABLE_EXPORTS also works.
target_link_options(silodem_render INTERFACE
  "$<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:LINKER:--export-dynamic-symbol=glxewInit>"
  "$<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:LINKER:--export-dynamic-symbol=glXGetProcAddressARB>")
