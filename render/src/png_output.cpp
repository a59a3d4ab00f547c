#include "silodem/render/png_output.h"

#include <unistd.h>

#include <vtkContextView.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkImageShrink3D.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <atomic>
#include <memory>
#include <string>
#include <system_error>

#include "silodem/render/image_check.h"
#include "silodem/render/offscreen_context.h"
#include "silodem/render/render_error.h"

namespace fs = std::filesystem;

namespace silodem::render {

namespace {

// Takes the renderers off the shared window whatever happens, so the next figure starts clean.
class Attached {
 public:
  Attached(vtkRenderWindow* window, const std::vector<vtkRenderer*>& layers)
      : window_(window), layers_(layers) {
    int topLayer = 0;
    for (vtkRenderer* r : layers_)
      if (r) {
        window_->AddRenderer(r);
        topLayer = std::max(topLayer, r->GetLayer());
      }
    window_->SetNumberOfLayers(topLayer + 1);
  }
  ~Attached() {
    for (vtkRenderer* r : layers_)
      if (r) window_->RemoveRenderer(r);
  }
  Attached(const Attached&) = delete;
  Attached& operator=(const Attached&) = delete;

 private:
  vtkRenderWindow* window_;
  std::vector<vtkRenderer*> layers_;
};

// Unique per process and call, beside the target so that the rename stays on one file system.
fs::path temporaryBeside(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  return target.parent_path() / ("." + target.filename().string() + ".tmp-" +
                                 std::to_string(::getpid()) + "-" + std::to_string(counter++));
}

}  // namespace

void renderToPng(const std::vector<vtkRenderer*>& layers, int width, int height, const fs::path& png,
                 OffscreenContext* context, int supersample) {
  supersample = std::clamp(supersample, 1, 4);
  if (width <= 0 || height <= 0 || width * supersample > 16384 || height * supersample > 16384)
    throw RenderError(png.string() + ": image size " + std::to_string(width) + "x" +
                      std::to_string(height) + " (x" + std::to_string(supersample) +
                      ") is outside 1..16384");
  std::unique_ptr<OffscreenContext> own;
  if (!context) {
    own = std::make_unique<OffscreenContext>(width, height);
    context = own.get();
  }
  vtkGenericOpenGLRenderWindow* window = context->window();
  window->SetSize(width * supersample, height * supersample);

  vtkSmartPointer<vtkImageData> image = vtkSmartPointer<vtkImageData>::New();
  {
    Attached attached(window, layers);
    window->Render();
    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(window);
    grab->SetInputBufferTypeToRGB();
    grab->ReadFrontBufferOff();  // VTK draws into the back buffer of its own framebuffer
    grab->ShouldRerenderOff();   // else it renders a second time
    grab->Update();
    if (supersample > 1) {
      vtkNew<vtkImageShrink3D> shrink;  // box filter: the mean of each s x s block
      shrink->SetInputConnection(grab->GetOutputPort());
      shrink->SetShrinkFactors(supersample, supersample, 1);
      shrink->AveragingOn();
      shrink->Update();
      image->DeepCopy(shrink->GetOutput());
    } else {
      image->DeepCopy(grab->GetOutput());
    }
  }

  const ImageStats stats = inspectImage(image);
  if (stats.width != width || stats.height != height)
    throw RenderError(png.string() + ": read back " + std::to_string(stats.width) + "x" +
                      std::to_string(stats.height) + " pixels, asked for " +
                      std::to_string(width) + "x" + std::to_string(height));
  requireDrawn(stats, png.string());

  std::error_code ec;
  if (!png.parent_path().empty()) fs::create_directories(png.parent_path(), ec);
  const fs::path tmp = temporaryBeside(png);
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(tmp.string().c_str());
  writer->SetInputData(image);
  writer->Write();
  if (writer->GetErrorCode() != 0 || !fs::is_regular_file(tmp, ec)) {
    fs::remove(tmp, ec);
    throw RenderError(png.string() + ": writing the PNG failed (is the folder writable?)");
  }
  fs::rename(tmp, png, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw RenderError(png.string() + ": cannot rename the temporary file into place");
  }
}

void renderToPng(vtkContextView* view, int width, int height, const fs::path& png,
                 OffscreenContext* context) {
  if (!view || !view->GetRenderer()) throw RenderError(png.string() + ": no view to render");
  vtkSmartPointer<vtkRenderer> renderer = view->GetRenderer();
  vtkRenderWindow* home = view->GetRenderWindow();
  // The view's own window is an X window that can never open here; lend its renderer out.
  if (home) home->RemoveRenderer(renderer);
  struct GiveBack {
    vtkRenderWindow* home;
    vtkRenderer* renderer;
    ~GiveBack() {
      if (home) home->AddRenderer(renderer);
    }
  } giveBack{home, renderer};
  renderToPng(std::vector<vtkRenderer*>{renderer}, width, height, png, context);
}

}  // namespace silodem::render
