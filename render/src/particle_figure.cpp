#include "silodem/render/particle_figure.h"

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCoordinate.h>
#include <vtkFloatArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPointGaussianMapper.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "panel_captions.h"
#include "silodem/render/png_output.h"
#include "silodem/render/render_error.h"
#include "text_style.h"

namespace silodem::render {

std::vector<int> categorize(const std::vector<double>& zInitial, const std::vector<int>& immobile,
                            const std::vector<std::pair<double, double>>& bands) {
  const std::size_t n = std::max(zInitial.size(), immobile.size());
  std::vector<int> category(n, particle_category::kRest);
  for (std::size_t i = 0; i < n; ++i) {
    if (i < immobile.size() && immobile[i] != 0) {
      category[i] = particle_category::kBase;
      continue;
    }
    if (i >= zInitial.size() || !std::isfinite(zInitial[i])) continue;
    for (std::size_t k = 0; k < bands.size(); ++k)
      if (zInitial[i] >= bands[k].first && zInitial[i] < bands[k].second) {
        category[i] = particle_category::kFirstBand + static_cast<int>(k);
        break;
      }
  }
  return category;
}

namespace {

// Sphere impostors: each splat is a disc of the particle's radius, shaded as a sphere lit from
// the viewer (Lambert, n_z = sqrt(1 - r^2)), so that touching spheres stay distinct.
constexpr const char* kSphereSplat =
    "//VTK::Color::Impl\n"
    "float dist2 = dot(offsetVCVSOutput.xy, offsetVCVSOutput.xy);\n"
    "if (dist2 > 1.0) { discard; }\n"
    "float shade = 0.3 + 0.7 * sqrt(1.0 - dist2);\n"
    "ambientColor *= shade;\n"
    "diffuseColor *= shade;\n";

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// 1, 2 or 5 times a power of ten, at least `raw`.
double niceStep(double raw) {
  if (!(raw > 0.0) || !std::isfinite(raw)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw * (1 - 1e-9)) return m * p;
  return 10.0 * p;
}

struct Extent {
  double zLo = kNaN, zHi = kNaN, radius = 0.0;
};

int categoryCount(const ParticleFigureOptions& o, const std::vector<ParticleSnapshot>& snaps) {
  int n = particle_category::kFirstBand + static_cast<int>(std::max(o.bandNames.size(), o.bandColours.size()));
  for (const auto& s : snaps)
    for (int c : s.category) n = std::max(n, c + 1);
  return n;
}

Rgb categoryColour(int c, const ParticleFigureOptions& o) {
  if (c == particle_category::kBase) return o.base;
  if (c < particle_category::kFirstBand) return o.rest;
  const std::size_t k = static_cast<std::size_t>(c - particle_category::kFirstBand);
  if (k < o.bandColours.size()) return o.bandColours[k];
  return particle_colours::kBands[k % particle_colours::kBands.size()];
}

std::string categoryName(int c, const ParticleFigureOptions& o) {
  if (c == particle_category::kBase) return o.baseName;
  if (c < particle_category::kFirstBand) return o.restName;
  const std::size_t k = static_cast<std::size_t>(c - particle_category::kFirstBand);
  if (k < o.bandNames.size() && !o.bandNames[k].empty()) return o.bandNames[k];
  return "band " + std::to_string(k + 1);
}

int normalizedCategory(const ParticleSnapshot& s, std::size_t i, int count) {
  const int c = i < s.category.size() ? s.category[i] : particle_category::kRest;
  return (c >= 0 && c < count) ? c : particle_category::kRest;
}

bool usable(const ParticleSnapshot& s, std::size_t i) {
  return std::isfinite(s.x[i]) && std::isfinite(s.y[i]) && std::isfinite(s.z[i]) &&
         std::isfinite(s.radius[i]) && s.radius[i] > 0.0;
}

std::size_t particleCount(const ParticleSnapshot& s) {
  return std::min({s.x.size(), s.y.size(), s.z.size(), s.radius.size()});
}

Extent extentOf(const std::vector<ParticleSnapshot>& snaps, const ParticleFigureOptions& o) {
  Extent e;
  double lo = INFINITY, hi = -INFINITY, r = 0.0;
  for (const auto& s : snaps)
    for (std::size_t i = 0; i < particleCount(s); ++i) {
      if (!usable(s, i)) continue;
      lo = std::min(lo, s.z[i] - s.radius[i]);
      hi = std::max(hi, s.z[i] + s.radius[i]);
      r = std::max(r, std::hypot(s.x[i], s.y[i]) + s.radius[i]);
    }
  if (!(lo < hi)) {  // nothing to draw: a frame of some size
    lo = 0.0;
    hi = 10.0;
  }
  e.zLo = std::isfinite(o.zMin) ? o.zMin : lo;
  e.zHi = std::isfinite(o.zMax) ? o.zMax : hi;
  if (!(e.zHi > e.zLo)) e.zHi = e.zLo + 1.0;
  e.radius = o.cylinderRadius > 0.0 ? o.cylinderRadius : (r > 0.0 ? r : 5.0);
  return e;
}

// Pixel layout of the figure: bands for title, panel labels and legend; an axis column.
struct Layout {
  int width = 0, height = 0;
  int title = 0, label = 0, legend = 0, axis = 0, right = 0;
  int fontTitle = 0, fontLabel = 0, fontLegend = 0, fontAxis = 0;
  int legendRows = 1;
  double pw = 0.0, x0 = 0.0;       // width of a panel, left of panel 0
  detail::PanelCaptions captions;  // fitted to the panel width
  double panelWidth() const { return double(width - axis - right); }
  double panelHeight() const { return double(height - title - label - legend); }
};

int textLines(const std::string& s) { return 1 + static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

// Rough width of a line of text: DejaVu Sans averages about 0.6 em a character.
double textWidth(const std::string& s, int font) { return 0.6 * font * static_cast<double>(s.size()); }

// Where each legend entry goes: (x of its swatch, row), filling rows left to right.
std::vector<std::pair<double, int>> legendPlaces(const std::vector<int>& cats, const ParticleFigureOptions& o,
                                                 int font, double width) {
  std::vector<std::pair<double, int>> places;
  const double margin = 2.0 * font;
  double x = margin;
  int row = 0;
  for (int c : cats) {
    const double entry = 1.6 * font + textWidth(categoryName(c, o), font) + 1.5 * font;
    if (x > margin && x + entry > width - margin) {
      ++row;
      x = margin;
    }
    places.push_back({x, row});
    x += entry;
  }
  return places;
}

// The layout for captions of `labelLines` lines.
Layout frameFor(const std::vector<ParticleSnapshot>& snaps, const ParticleFigureOptions& o, const Extent& e,
                const std::vector<int>& legendCats, int labelLines) {
  const std::size_t panels = std::max<std::size_t>(snaps.size(), 1);
  // The half packing seen side-on, plus a margin for the wall lines.
  const double aspect = (e.zHi - e.zLo) * 1.03 / (2.0 * e.radius * 1.12);  // height / width
  int width = o.width, height = o.height;
  const bool strip = snaps.size() > 1;
  const double guess = strip ? (width > 0 ? width : 1600) : (height > 0 ? height : 1600);
  const double f = std::clamp(guess / 1600.0, 0.6, 1.6);
  Layout L;
  L.fontTitle = int(32 * f);
  L.fontLabel = int(24 * f);
  L.fontLegend = int(24 * f);
  L.fontAxis = int(22 * f);
  L.title = o.title.empty() ? int(0.8 * L.fontTitle) : int(2.2 * L.fontTitle);
  L.label = int((0.9 + 1.35 * labelLines) * L.fontLabel);
  L.axis = int(5.5 * L.fontAxis);
  L.right = int(1.0 * L.fontAxis);

  auto legendRowsFor = [&](int w) {
    int rows = 1;
    for (const auto& at : legendPlaces(legendCats, o, L.fontLegend, w)) rows = std::max(rows, at.second + 1);
    return rows;
  };

  if (width <= 0 && height <= 0) {
    if (strip) {
      width = 1600;
    } else {
      height = aspect > 5.0 ? 2400 : 1600;  // a tall silo gets more pixels per particle
    }
  }
  if (width > 0 && height <= 0) {
    L.legendRows = legendRowsFor(width);
    L.legend = int(L.legendRows * 1.8 * L.fontLegend + 0.6 * L.fontLegend);
    const double pw = double(width - L.axis - L.right) / double(panels);
    height = int(L.title + L.label + L.legend + pw * aspect);
    height = std::clamp(height, 500, 2600);
  } else if (height > 0 && width <= 0) {
    const double ph = height - L.title - L.label - 2.4 * L.fontLegend;
    width = int(L.axis + L.right + panels * std::max(ph / aspect, 10.0));
    width = std::clamp(width, 760, 2400);
    L.legendRows = legendRowsFor(width);
    L.legend = int(L.legendRows * 1.8 * L.fontLegend + 0.6 * L.fontLegend);
  } else {
    L.legendRows = legendRowsFor(width);
    L.legend = int(L.legendRows * 1.8 * L.fontLegend + 0.6 * L.fontLegend);
  }
  L.width = width;
  L.height = height;
  if (L.panelHeight() < 50 || L.panelWidth() < 20 * double(panels))
    throw RenderError("particle figure: " + std::to_string(width) + "x" + std::to_string(height) +
                      " px leaves no room for " + std::to_string(panels) + " panel(s)");
  // Panels no wider than the packing needs; the axis and panels are centred as a group when
  // the image is wider (room kept for title and legend).
  const double needed = L.panelHeight() * 2.0 * e.radius * 1.12 / ((e.zHi - e.zLo) * 1.03);
  L.pw = std::min(L.panelWidth() / double(panels), std::max(needed, 1.0));
  L.x0 = L.axis + 0.5 * (L.panelWidth() - L.pw * double(panels));
  return L;
}

Layout layoutFor(const std::vector<ParticleSnapshot>& snaps, const ParticleFigureOptions& o,
                 const Extent& e, const std::vector<int>& legendCats) {
  std::vector<std::string> labels;
  int labelLines = 1;
  for (const auto& s : snaps) {
    labels.push_back(s.label);
    labelLines = std::max(labelLines, textLines(s.label));
  }
  // Wrapped captions need a taller band, which can narrow the panels and wrap them further:
  // a few rounds settle it (the lines only grow).
  Layout L;
  for (int round = 0; round < 4; ++round) {
    L = frameFor(snaps, o, e, legendCats, labelLines);
    // Neighbours keep half an em apart; a lone panel's caption may use the image's width.
    const double centre = L.x0 + 0.5 * L.pw;
    const double room = snaps.size() > 1 ? L.pw - 0.5 * L.fontLabel
                                         : 2.0 * std::min(centre, L.width - centre) - L.fontLabel;
    L.captions = detail::fitPanelCaptions(labels, room, L.fontLabel, std::max(12, int(0.6 * L.fontLabel)));
    if (L.captions.lines <= labelLines) break;
    labelLines = L.captions.lines;
  }
  return L;
}

vtkSmartPointer<vtkActor> particleActor(const ParticleSnapshot& s, const ParticleFigureOptions& o,
                                        int categories, ParticleFigureInfo& info) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  vtkNew<vtkFloatArray> radius;
  radius->SetName("radius");
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetName("colours");
  colours->SetNumberOfComponents(3);
  std::vector<std::array<unsigned char, 3>> palette(categories);
  for (int c = 0; c < categories; ++c) {
    const Rgb rgb = categoryColour(c, o);
    palette[c] = {rgb.r, rgb.g, rgb.b};
  }
  for (std::size_t i = 0; i < particleCount(s); ++i) {
    if (!usable(s, i) || s.y[i] > o.cutY) continue;  // the cut: keep the far half
    const int c = normalizedCategory(s, i, categories);
    points->InsertNextPoint(s.x[i], s.y[i], s.z[i]);
    radius->InsertNextValue(static_cast<float>(s.radius[i]));
    colours->InsertNextTypedTuple(palette[c].data());
    ++info.perCategory[c];
    ++info.drawn;
  }
  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->GetPointData()->AddArray(radius);
  data->GetPointData()->AddArray(colours);

  vtkNew<vtkPointGaussianMapper> mapper;
  mapper->SetInputData(data);
  mapper->SetScaleArray("radius");
  mapper->SetScaleFactor(1.0);
  mapper->SetSplatShaderCode(kSphereSplat);
  mapper->SetTriangleScale(1.0f);  // the disc fills the splat; no fragments wasted
  mapper->EmissiveOff();           // opaque spheres, depth-tested, not additive glow
  mapper->SetScalarModeToUsePointFieldData();
  mapper->SelectColorArray("colours");
  mapper->SetColorModeToDirectScalars();
  mapper->ScalarVisibilityOn();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetAmbient(0.0);
  actor->GetProperty()->SetDiffuse(1.0);
  actor->GetProperty()->SetSpecular(0.0);
  return actor;
}

// The side wall, cut by the same plane: two light vertical lines at x = +-R, in front.
vtkSmartPointer<vtkActor> wallActor(const Extent& e, double yFront, double lineWidth) {
  vtkNew<vtkPoints> points;
  points->InsertNextPoint(-e.radius, yFront, e.zLo);
  points->InsertNextPoint(-e.radius, yFront, e.zHi);
  points->InsertNextPoint(e.radius, yFront, e.zLo);
  points->InsertNextPoint(e.radius, yFront, e.zHi);
  vtkNew<vtkCellArray> lines;
  const vtkIdType a[2] = {0, 1}, b[2] = {2, 3};
  lines->InsertNextCell(2, a);
  lines->InsertNextCell(2, b);
  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->SetLines(lines);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(data);
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  const auto grey = kNeutralGrey.unit();
  actor->GetProperty()->SetColor(grey[0], grey[1], grey[2]);
  actor->GetProperty()->SetLighting(false);
  actor->GetProperty()->SetLineWidth(static_cast<float>(lineWidth));
  return actor;
}

vtkSmartPointer<vtkTextActor> text(const std::string& s, int font, bool bold, double x, double y,
                                   int hAlign /*0 left, 1 centre*/, double angle = 0.0) {
  auto t = vtkSmartPointer<vtkTextActor>::New();
  t->SetInput(s.c_str());
  detail::setFont(t->GetTextProperty(), font, bold);
  if (hAlign == 1)
    t->GetTextProperty()->SetJustificationToCentered();
  else
    t->GetTextProperty()->SetJustificationToLeft();
  t->GetTextProperty()->SetVerticalJustificationToCentered();
  t->GetTextProperty()->SetOrientation(angle);
  t->GetPositionCoordinate()->SetCoordinateSystemToDisplay();
  t->GetPositionCoordinate()->SetValue(x, y);
  return t;
}

vtkSmartPointer<vtkActor2D> swatch(double x, double y, double size, const Rgb& c) {
  vtkNew<vtkPoints> points;
  points->InsertNextPoint(x, y, 0);
  points->InsertNextPoint(x + size, y, 0);
  points->InsertNextPoint(x + size, y + size, 0);
  points->InsertNextPoint(x, y + size, 0);
  vtkNew<vtkCellArray> quads;
  const vtkIdType q[4] = {0, 1, 2, 3};
  quads->InsertNextCell(4, q);
  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->SetPolys(quads);
  vtkNew<vtkPolyDataMapper2D> mapper;
  mapper->SetInputData(data);
  auto actor = vtkSmartPointer<vtkActor2D>::New();
  actor->SetMapper(mapper);
  const auto u = c.unit();
  actor->GetProperty()->SetColor(u[0], u[1], u[2]);
  return actor;
}

}  // namespace

ParticleFigureInfo renderParticleStrip(const std::vector<ParticleSnapshot>& snapshotsIn,
                                       const ParticleFigureOptions& o, const std::filesystem::path& png,
                                       OffscreenContext* context) {
  std::vector<ParticleSnapshot> const* snaps = &snapshotsIn;
  std::vector<ParticleSnapshot> placeholder;
  if (snapshotsIn.empty()) {  // still a figure: one empty panel
    placeholder.push_back(ParticleSnapshot{"no snapshot", {}, {}, {}, {}, {}});
    snaps = &placeholder;
  }
  const int categories = categoryCount(o, *snaps);
  const Extent e = extentOf(*snaps, o);

  ParticleFigureInfo info;
  info.perCategory.assign(categories, 0);
  std::vector<vtkSmartPointer<vtkActor>> actors;
  for (const auto& s : *snaps) actors.push_back(particleActor(s, o, categories, info));

  // Legend: the categories that appear, base first, bands, then the rest.
  std::vector<int> legendCats;
  if (info.perCategory[particle_category::kBase] > 0) legendCats.push_back(particle_category::kBase);
  for (int c = particle_category::kFirstBand; c < categories; ++c)
    if (info.perCategory[c] > 0) legendCats.push_back(c);
  if (info.perCategory[particle_category::kRest] > 0) legendCats.push_back(particle_category::kRest);

  const Layout L = layoutFor(*snaps, o, e, legendCats);
  info.width = L.width;
  info.height = L.height;
  const double W = L.width, H = L.height;
  const std::size_t panels = snaps->size();
  const double ph = L.panelHeight();
  const double y0 = L.legend;  // bottom of the panels, pixels
  const double pw = L.pw, x0 = L.x0;

  // One orthographic camera for all panels, so that heights compare across snapshots.
  const double zc = 0.5 * (e.zLo + e.zHi);
  const double scale = std::max(0.5 * (e.zHi - e.zLo) * 1.03, e.radius * 1.12 * ph / pw);
  double maxRadius = 0.5;
  for (const auto& s : *snaps)
    for (std::size_t i = 0; i < particleCount(s); ++i)
      if (usable(s, i)) maxRadius = std::max(maxRadius, s.radius[i]);

  std::vector<vtkSmartPointer<vtkRenderer>> renderers;
  auto background = vtkSmartPointer<vtkRenderer>::New();  // white behind everything
  background->SetBackground(1, 1, 1);
  renderers.push_back(background);
  for (std::size_t p = 0; p < panels; ++p) {
    auto r = vtkSmartPointer<vtkRenderer>::New();
    r->SetBackground(1, 1, 1);
    r->SetViewport((x0 + p * pw) / W, y0 / H, (x0 + (p + 1) * pw) / W, (y0 + ph) / H);
    r->AddActor(actors[p]);
    r->AddActor(wallActor(e, o.cutY + maxRadius + 0.5, std::max(1.5, 2.0 * L.fontAxis / 22.0)));
    vtkCamera* cam = r->GetActiveCamera();
    cam->ParallelProjectionOn();
    cam->SetFocalPoint(0.0, o.cutY, zc);
    cam->SetPosition(0.0, o.cutY + 10.0 * (e.zHi - e.zLo + e.radius), zc);
    cam->SetViewUp(0.0, 0.0, 1.0);
    cam->SetParallelScale(scale);
    r->ResetCameraClippingRange();
    renderers.push_back(r);
  }

  // Everything flat goes into one overlay on top, in window pixels.
  auto overlay = vtkSmartPointer<vtkRenderer>::New();
  overlay->SetLayer(1);
  overlay->SetInteractive(0);
  if (!o.title.empty()) overlay->AddActor2D(text(o.title, L.fontTitle, true, W / 2, H - L.title / 2.0, 1));
  for (std::size_t p = 0; p < panels; ++p) {
    const double cx = x0 + (p + 0.5) * pw, cy = y0 + ph + L.label / 2.0;
    auto caption = text(L.captions.texts[p], L.captions.font, false, cx, cy, 1);
    const auto box = detail::textBox(caption->GetTextProperty(), L.captions.texts[p]);
    info.captions.push_back({int(std::floor(cx)) + box[0], int(std::floor(cy)) + box[2],
                             int(std::floor(cx)) + box[1] + 1, int(std::floor(cy)) + box[3] + 1});
    overlay->AddActor2D(caption);
  }
  info.captionFont = L.captions.font;

  // The z axis, left of the first panel, on the camera's own mapping of z to pixels. It spans
  // the round values inside the packing's range: VTK's own label adjustment would change the
  // range without moving the ends, and the labels would lie.
  auto pixelOfZ = [&](double z) { return y0 + 0.5 * ph + (z - zc) * ph / (2.0 * scale); };
  const int wanted = std::clamp(int(ph / (3.5 * L.fontAxis)), 2, 10);
  const double step = niceStep((e.zHi - e.zLo) / wanted);
  const double tickLo = std::ceil(e.zLo / step - 1e-9) * step, tickHi = std::floor(e.zHi / step + 1e-9) * step;
  // Drawn by hand: vtkAxisActor2D rescales its fonts with the window whatever it is told.
  if (tickHi > tickLo) {
    const double ax = x0 - 0.3 * L.fontAxis, tick = 0.45 * L.fontAxis;
    vtkNew<vtkPoints> points;
    vtkNew<vtkCellArray> lines;
    auto segment = [&](double xa, double ya, double xb, double yb) {
      const vtkIdType ids[2] = {points->InsertNextPoint(xa, ya, 0), points->InsertNextPoint(xb, yb, 0)};
      lines->InsertNextCell(2, ids);
    };
    segment(ax, pixelOfZ(tickLo), ax, pixelOfZ(tickHi));
    const int ticks = int(std::lround((tickHi - tickLo) / step));
    for (int k = 0; k <= ticks; ++k) {
      const double z = tickLo + k * step, py = pixelOfZ(z);
      segment(ax - tick, py, ax, py);
      std::ostringstream label;
      label << (std::abs(z) < 1e-9 * step ? 0.0 : z);
      auto t = text(label.str(), L.fontAxis, false, ax - 1.4 * tick, py, 0);
      t->GetTextProperty()->SetJustificationToRight();
      overlay->AddActor2D(t);
    }
    vtkNew<vtkPolyData> data;
    data->SetPoints(points);
    data->SetLines(lines);
    vtkNew<vtkPolyDataMapper2D> mapper;
    mapper->SetInputData(data);
    vtkNew<vtkActor2D> axis;
    axis->SetMapper(mapper);
    axis->GetProperty()->SetColor(0.2, 0.2, 0.2);
    axis->GetProperty()->SetLineWidth(std::max(1.5f, 0.08f * L.fontAxis));
    overlay->AddActor2D(axis);
  }
  overlay->AddActor2D(text("z (d)", L.fontAxis, true, x0 - L.axis + 0.9 * L.fontAxis, y0 + 0.5 * ph, 1, 90.0));

  // Legend rows under the panels: colour square, name.
  {
    const double box = 1.0 * L.fontLegend, rowH = 1.8 * L.fontLegend;
    const auto places = legendPlaces(legendCats, o, L.fontLegend, W);
    for (std::size_t k = 0; k < legendCats.size(); ++k) {
      const double x = places[k].first;
      const double yc = L.legend - 0.3 * L.fontLegend - (places[k].second + 0.5) * rowH;
      overlay->AddActor2D(swatch(x, yc - box / 2, box, categoryColour(legendCats[k], o)));
      overlay->AddActor2D(text(categoryName(legendCats[k], o), L.fontLegend, false, x + 1.6 * L.fontLegend, yc, 0));
    }
  }
  renderers.push_back(overlay);

  std::vector<vtkRenderer*> layers;
  for (auto& r : renderers) layers.push_back(r);
  renderToPng(layers, L.width, L.height, png, context);
  return info;
}

ParticleFigureInfo renderParticles(const ParticleSnapshot& snapshot, const ParticleFigureOptions& options,
                                   const std::filesystem::path& png, OffscreenContext* context) {
  return renderParticleStrip(std::vector<ParticleSnapshot>{snapshot}, options, png, context);
}

}  // namespace silodem::render
