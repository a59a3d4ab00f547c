#pragma once
// An OpenGL context with no display: Mesa's OSMesa rendering into memory, wrapped in a
// vtkGenericOpenGLRenderWindow. Debian's VTK 9.1 is built for X only, so this is the one route
// that renders on a headless machine (see docs/rendering.md).

#include <memory>
#include <string>

class vtkGenericOpenGLRenderWindow;

namespace silodem::render {

// One context + one VTK window. Reuse it for many figures: VTK caches compiled shaders per
// window, and the first render in a fresh window pays for compiling them.
// Not copyable; use from one thread at a time (each thread may own its own).
//
// The constructor checks the two things that fail silently otherwise and throws RenderError:
//  - OpenGL calls must reach OSMesa (link OSMesa before libGL, else every image is black);
//  - the GLEW overrides of render/src/gl_overrides.c must be the ones the program exports
//    (mark the executable ENABLE_EXPORTS).
class OffscreenContext {
 public:
  explicit OffscreenContext(int width = 640, int height = 480);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  // The window to add renderers to. Resizing it is fine: the buffer follows on the next render.
  vtkGenericOpenGLRenderWindow* window();

  // GL_RENDERER and GL_VERSION as Mesa reports them, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string glRenderer() const;
  std::string glVersion() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace silodem::render
