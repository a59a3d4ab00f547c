/* Two symbols that Debian's GLEW (a GLX build) calls through the PLT; defining them in the
 * program makes GLEW work on an OSMesa context with no X display (docs/rendering.md):
 *  - glxewInit: GLEW's glewInit() calls it after loading the core functions and fails without a
 *    display, which VTK 9.1 treats as fatal; we report success (GLEW_OK is 0).
 *  - glXGetProcAddressARB: GLEW loads every function pointer through it; libglvnd's version knows
 *    nothing of OSMesa, so forward to OSMesa's own lookup.
 * They only win if the executable exports them (ENABLE_EXPORTS, or the --export-dynamic-symbol
 * link options that silodem_render adds to executables). offscreen_context.cpp takes their
 * addresses, which also pulls this object out of the static library into every program that
 * renders. */
#include <GL/osmesa.h>

typedef void (*silodem_gl_proc)(void);

unsigned int glxewInit(void) { return 0u; }

silodem_gl_proc glXGetProcAddressARB(const unsigned char* name) {
  return (silodem_gl_proc)OSMesaGetProcAddress((const char*)name);
}
