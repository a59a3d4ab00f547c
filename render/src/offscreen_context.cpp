#include "silodem/render/offscreen_context.h"

#include <GL/osmesa.h>
#include <dlfcn.h>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <vector>

#include "silodem/render/render_error.h"

// Defined in gl_overrides.c.
extern "C" unsigned int glxewInit(void);
extern "C" void (*glXGetProcAddressARB(const unsigned char*))(void);

namespace silodem::render {

struct OffscreenContext::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;  // RGBA, what OSMesa draws into
  int bufferWidth = 0, bufferHeight = 0;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkCallbackCommand> makeCurrent, isCurrent;
  unsigned long makeCurrentTag = 0, isCurrentTag = 0;

  void bind(int width, int height) {
    width = std::max(width, 1);
    height = std::max(height, 1);
    if (width != bufferWidth || height != bufferHeight) {
      buffer.assign(static_cast<std::size_t>(width) * height * 4, 0);
      bufferWidth = width;
      bufferHeight = height;
    }
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, width, height))
      throw RenderError("OSMesaMakeCurrent failed for a " + std::to_string(width) + "x" +
                        std::to_string(height) + " buffer");
  }
};

namespace {

// GLEW resolves glxewInit / glXGetProcAddressARB through the global symbol scope; if the
// executable does not export ours, libGLEW's own are found and VTK fails (or logs on every render).
void requireExportedOverrides() {
  void* exportedInit = dlsym(RTLD_DEFAULT, "glxewInit");
  void* exportedProc = dlsym(RTLD_DEFAULT, "glXGetProcAddressARB");
  if (exportedInit != reinterpret_cast<void*>(&glxewInit) ||
      exportedProc != reinterpret_cast<void*>(&glXGetProcAddressARB))
    throw RenderError(
        "the GLEW overrides (glxewInit, glXGetProcAddressARB) are not the program's exported "
        "symbols: link the executable with ENABLE_EXPORTS (see docs/rendering.md)");
}

std::string glString(GLenum name) {
  const auto* s = reinterpret_cast<const char*>(glGetString(name));
  return s ? std::string(s) : std::string();
}

}  // namespace

OffscreenContext::OffscreenContext(int width, int height) : impl_(std::make_unique<Impl>()) {
  requireExportedOverrides();
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                         OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                         OSMESA_CONTEXT_MINOR_VERSION, 2, 0};
  impl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!impl_->context) throw RenderError("OSMesaCreateContextAttribs failed (core profile 3.2)");
  impl_->bind(width, height);
  // With libGL ahead of OSMesa in symbol lookup, glGetString returns NULL and every image comes
  // out black without any error: catch it here, once.
  if (glString(GL_VERSION).empty()) {
    OSMesaDestroyContext(impl_->context);
    impl_->context = nullptr;
    throw RenderError(
        "glGetString returned NULL: OpenGL calls do not reach OSMesa. Link pkg-config 'osmesa' "
        "before libGL/libOpenGL (see docs/rendering.md)");
  }

  auto& w = impl_->window;
  w = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  w->SetSize(std::max(width, 1), std::max(height, 1));
  w->SetIsDirect(1);
  w->SetSupportsOpenGL(1);
  w->SetIsCurrent(true);
  w->SetReadyForRendering(true);
  w->SetOwnContext(0);
  // No multisampling: with it, VTK 9.1 drops rows out of text glyphs at some positions (the
  // descenders of axis titles). Charts are supersampled instead (renderToPng's `supersample`).
  w->SetMultiSamples(0);
  // Lambdas, not free functions: they need the private Impl. VTK asks to make current before
  // every render (the buffer follows the window size) and asks whether it is current.
  impl_->makeCurrent->SetCallback([](vtkObject* caller, unsigned long, void* clientData, void*) {
    const int* size = static_cast<vtkGenericOpenGLRenderWindow*>(caller)->GetSize();
    static_cast<Impl*>(clientData)->bind(size[0], size[1]);
  });
  impl_->makeCurrent->SetClientData(impl_.get());
  impl_->isCurrent->SetCallback([](vtkObject*, unsigned long, void* clientData, void* callData) {
    const auto* impl = static_cast<Impl*>(clientData);
    *static_cast<bool*>(callData) = impl->context && OSMesaGetCurrentContext() == impl->context;
  });
  impl_->isCurrent->SetClientData(impl_.get());
  impl_->makeCurrentTag = w->AddObserver(vtkCommand::WindowMakeCurrentEvent, impl_->makeCurrent);
  impl_->isCurrentTag = w->AddObserver(vtkCommand::WindowIsCurrentEvent, impl_->isCurrent);
}

OffscreenContext::~OffscreenContext() {
  // Order from docs/rendering.md: current, Finalize, observers off, window, context.
  if (impl_->window) {
    impl_->window->MakeCurrent();
    impl_->window->Finalize();
    impl_->window->RemoveObserver(impl_->makeCurrentTag);
    impl_->window->RemoveObserver(impl_->isCurrentTag);
    impl_->window = nullptr;
  }
  if (impl_->context) OSMesaDestroyContext(impl_->context);
}

vtkGenericOpenGLRenderWindow* OffscreenContext::window() { return impl_->window; }

std::string OffscreenContext::glRenderer() const {
  impl_->window->MakeCurrent();
  return glString(GL_RENDERER);
}

std::string OffscreenContext::glVersion() const {
  impl_->window->MakeCurrent();
  return glString(GL_VERSION);
}

}  // namespace silodem::render
