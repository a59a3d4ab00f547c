#include "silodem/render/image_check.h"

#include <vtkExtractVOI.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <unordered_map>

#include "silodem/render/render_error.h"

namespace silodem::render {

namespace {

// Squared distance of pixel p from probe c under the chosen matching rule.
double mismatch(const double p[3], const Rgb& c, ColourMatch match) {
  const double cv[3] = {double(c.r), double(c.g), double(c.b)};
  double scale = 1.0;
  if (match == ColourMatch::Shaded) {
    const double cc = cv[0] * cv[0] + cv[1] * cv[1] + cv[2] * cv[2];
    if (cc <= 0.0) return std::numeric_limits<double>::infinity();  // black has no hue
    scale = (p[0] * cv[0] + p[1] * cv[1] + p[2] * cv[2]) / cc;
    if (scale < 0.3 || scale > 1.6) return std::numeric_limits<double>::infinity();
  }
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double d = p[k] - scale * cv[k];
    d2 += d * d;
  }
  return d2;
}

}  // namespace

ImageStats inspectImage(vtkImageData* image, const std::vector<Rgb>& probes, double tolerance,
                        ColourMatch match) {
  ImageStats s;
  s.fractions.assign(probes.size(), 0.0);
  if (!image) return s;
  int dims[3];
  image->GetDimensions(dims);
  s.width = dims[0];
  s.height = dims[1];
  auto* pixels = vtkUnsignedCharArray::SafeDownCast(image->GetPointData()->GetScalars());
  const long long n = static_cast<long long>(dims[0]) * dims[1];
  if (!pixels || n <= 0 || pixels->GetNumberOfComponents() < 3 || pixels->GetNumberOfTuples() < n)
    return s;

  const int nc = pixels->GetNumberOfComponents();
  const unsigned char* data = pixels->GetPointer(0);
  const double tol2 = tolerance * tolerance;
  std::unordered_map<std::uint32_t, long long> counts;
  std::vector<long long> matched(probes.size(), 0);
  double brightness = 0.0;
  bool uniform = true;
  for (long long i = 0; i < n; ++i) {
    const unsigned char* q = data + i * nc;
    if (uniform)
      for (int k = 0; k < 3; ++k)
        if (std::abs(int(q[k]) - int(data[k])) > 2) uniform = false;
    ++counts[(std::uint32_t(q[0]) << 16) | (std::uint32_t(q[1]) << 8) | q[2]];
    brightness += (double(q[0]) + q[1] + q[2]) / 3.0;
    if (probes.empty()) continue;
    const double p[3] = {double(q[0]), double(q[1]), double(q[2])};
    double best = tol2;
    int bestProbe = -1;
    for (std::size_t j = 0; j < probes.size(); ++j) {
      const double d2 = mismatch(p, probes[j], match);
      if (d2 <= best) {
        best = d2;
        bestProbe = static_cast<int>(j);
      }
    }
    if (bestProbe >= 0) ++matched[bestProbe];
  }
  std::uint32_t bg = 0;
  long long bgCount = -1;
  for (const auto& [colour, count] : counts)
    if (count > bgCount) {
      bg = colour;
      bgCount = count;
    }
  s.uniform = uniform;
  s.background = Rgb{static_cast<unsigned char>(bg >> 16), static_cast<unsigned char>(bg >> 8),
                     static_cast<unsigned char>(bg)};
  s.backgroundFraction = double(bgCount) / double(n);
  s.meanBrightness = brightness / double(n);
  for (std::size_t j = 0; j < probes.size(); ++j) s.fractions[j] = double(matched[j]) / double(n);
  return s;
}

namespace {

vtkSmartPointer<vtkImageData> readPng(const std::filesystem::path& png) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(png, ec))
    throw RenderError("cannot read image " + png.string() + ": no such file");
  vtkNew<vtkPNGReader> reader;
  if (!reader->CanReadFile(png.string().c_str()))
    throw RenderError("cannot read image " + png.string() + ": not a PNG");
  reader->SetFileName(png.string().c_str());
  reader->Update();
  if (reader->GetErrorCode() != 0)
    throw RenderError("cannot read image " + png.string() + ": vtkPNGReader failed");
  vtkSmartPointer<vtkImageData> image = reader->GetOutput();
  return image;
}

}  // namespace

ImageStats inspectPng(const std::filesystem::path& png, const std::vector<Rgb>& probes,
                      double tolerance, ColourMatch match) {
  return inspectImage(readPng(png), probes, tolerance, match);
}

ImageStats inspectPng(const std::filesystem::path& png, const PixelBox& box, const std::vector<Rgb>& probes,
                      double tolerance, ColourMatch match) {
  vtkSmartPointer<vtkImageData> image = readPng(png);
  int dims[3];
  image->GetDimensions(dims);
  const int x0 = std::max(box.x0, 0), y0 = std::max(box.y0, 0);
  const int x1 = std::min(box.x1, dims[0]), y1 = std::min(box.y1, dims[1]);
  if (x1 <= x0 || y1 <= y0) return inspectImage(nullptr, probes, tolerance, match);
  vtkNew<vtkExtractVOI> crop;
  crop->SetInputData(image);
  crop->SetVOI(x0, x1 - 1, y0, y1 - 1, 0, 0);
  crop->Update();
  return inspectImage(crop->GetOutput(), probes, tolerance, match);
}

void requireDrawn(const ImageStats& stats, const std::string& what) {
  std::ostringstream msg;
  if (stats.width <= 0 || stats.height <= 0) {
    msg << what << ": no image was read back";
  } else if (stats.uniform) {
    msg << what << ": the image is uniform (rgb " << int(stats.background.r) << ","
        << int(stats.background.g) << "," << int(stats.background.b) << ")";
    if (stats.meanBrightness < 3.0)
      msg << ", all black: OpenGL calls probably went to libGL instead of OSMesa "
             "(link order, see docs/rendering.md)";
  } else if (stats.backgroundFraction > 0.999) {
    msg << what << ": the image is essentially empty (" << (1.0 - stats.backgroundFraction) * 100.0
        << " % of pixels differ from the background)";
  } else {
    return;
  }
  throw RenderError(msg.str());
}

}  // namespace silodem::render
