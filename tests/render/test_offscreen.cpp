// The off-screen context itself, and the writer's refusal of black / uniform images.

#include <gtest/gtest.h>

#include <vtkActor.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkFloatArray.h>
#include <vtkPlot.h>
#include <vtkTable.h>
#include <vtkNew.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>

#include <filesystem>

#include "silodem/render/image_check.h"
#include "silodem/render/offscreen_context.h"
#include "silodem/render/png_output.h"
#include "silodem/render/render_error.h"
#include "test_fixture.h"

namespace fs = std::filesystem;
using namespace silodem::render;

TEST(Offscreen, ReportsMesaRenderer) {
  OffscreenContext ctx(64, 64);
  // A NULL glGetString would mean libGL got VTK's calls (black images); the context refuses that.
  EXPECT_FALSE(ctx.glVersion().empty());
  EXPECT_FALSE(ctx.glRenderer().empty());
}

TEST(Offscreen, SphereRendersWithColour) {
  TempDir dir("offscreen");
  vtkNew<vtkSphereSource> sphere;
  sphere->SetThetaResolution(48);
  sphere->SetPhiResolution(48);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(sphere->GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(0.8, 0.2, 0.15);
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(1, 1, 1);
  renderer->AddActor(actor);
  const fs::path png = dir.path() / "sphere.png";
  OffscreenContext ctx;
  renderToPng(renderer, 320, 200, png, &ctx);
  const ImageStats s = inspectPng(png, {Rgb{204, 51, 38}}, 40.0, ColourMatch::Shaded);
  EXPECT_EQ(s.width, 320);
  EXPECT_EQ(s.height, 200);
  EXPECT_FALSE(s.uniform);
  EXPECT_GT(s.fractions[0], 0.1);
  EXPECT_LT(s.fractions[0], 0.6);
  // The same window again at another size: the buffer must follow.
  renderToPng(renderer, 150, 170, png, &ctx);
  EXPECT_EQ(inspectPng(png).width, 150);
}

TEST(Offscreen, BlackImageIsRefusedAndNotWritten) {
  TempDir dir("black");
  vtkNew<vtkRenderer> renderer;  // nothing in it, black background: what the link-order trap gives
  renderer->SetBackground(0, 0, 0);
  const fs::path png = dir.path() / "black.png";
  try {
    renderToPng(renderer, 200, 100, png);
    FAIL() << "a black image was accepted";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("uniform"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("black"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(png));
  // No temporary left behind either.
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(Offscreen, UniformWhiteImageIsRefused) {
  TempDir dir("white");
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(1, 1, 1);
  EXPECT_THROW(renderToPng(renderer, 100, 100, dir.path() / "white.png"), RenderError);
}

TEST(ImageCheck, ReportsUniformAndMissingFiles) {
  ImageStats blank;
  blank.width = 10;
  blank.height = 10;
  blank.uniform = true;
  EXPECT_THROW(requireDrawn(blank, "x"), RenderError);
  EXPECT_THROW(inspectPng("/nonexistent/none.png"), RenderError);
}

TEST(Offscreen, ContextViewRendersAndKeepsItsRenderer) {
  TempDir dir("view");
  vtkNew<vtkContextView> view;
  view->GetRenderer()->SetBackground(1, 1, 1);
  vtkNew<vtkChartXY> chart;
  view->GetScene()->AddItem(chart);
  vtkNew<vtkTable> table;
  vtkNew<vtkFloatArray> x, y;
  x->SetName("x");
  y->SetName("y");
  table->AddColumn(x);
  table->AddColumn(y);
  table->SetNumberOfRows(20);
  for (int i = 0; i < 20; ++i) {
    table->SetValue(i, 0, i);
    table->SetValue(i, 1, i * i);
  }
  vtkPlot* line = chart->AddPlot(vtkChart::LINE);
  line->SetInputData(table, 0, 1);
  line->SetColor(200, 30, 30, 255);
  line->SetWidth(4.0);
  const fs::path png = dir.path() / "view.png";
  renderToPng(view.GetPointer(), 400, 300, png);
  const ImageStats s = inspectPng(png, {Rgb{200, 30, 30}}, 50.0);
  EXPECT_EQ(s.width, 400);
  EXPECT_GT(s.fractions[0], 1e-3);
  // The renderer went back to the view.
  EXPECT_EQ(view->GetRenderer()->GetRenderWindow(), view->GetRenderWindow());
}
