#include "offscreen_gl.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>


#include <vtkCallbackCommand.h>
#include <vtkCommand.h>

// VTK's GLEW (built for GLX) resolves GL entry points through glXGetProcAddressARB and asks GLX
// for its display and version. These stand-ins, exported from the executable (ENABLE_EXPORTS),
// take precedence over libGLX's and forward to EGL, so GLEW initialises on our EGL context.
// The program never uses GLX itself.
extern "C" {
using chute_gl_proc = void (*)();
__attribute__((visibility("default"))) chute_gl_proc glXGetProcAddressARB(const unsigned char* name) {
  return reinterpret_cast<chute_gl_proc>(eglGetProcAddress(reinterpret_cast<const char*>(name)));
}
__attribute__((visibility("default"))) chute_gl_proc glXGetProcAddress(const unsigned char* name) {
  return glXGetProcAddressARB(name);
}
// GLEW only checks that a display exists; it is never dereferenced.
static int chute_fake_display;
__attribute__((visibility("default"))) void* glXGetCurrentDisplay() { return &chute_fake_display; }
__attribute__((visibility("default"))) int glXQueryVersion(void*, int* major, int* minor) {
  if (major) *major = 1;
  if (minor) *minor = 4;
  return 1;
}
__attribute__((visibility("default"))) const char* glXGetClientString(void*, int) { return ""; }
}

namespace chute {

namespace {

struct EglContext {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  std::string error;  // why creation failed ("" = ok)

  EglContext() {
    auto get_platform_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_platform_display) {
      error = "EGL lacks eglGetPlatformDisplayEXT (install libegl-mesa0)";
      return;
    }
    display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor)) {
      error = "cannot open Mesa's surfaceless EGL display (install libegl-mesa0 and libgl1-mesa-dri)";
      return;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
      error = "EGL cannot bind desktop OpenGL";
      return;
    }
    const EGLint config_attr[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8,
                                  EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8, EGL_DEPTH_SIZE, 24, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint n = 0;
    if (!eglChooseConfig(display, config_attr, &config, 1, &n) || n < 1) config = nullptr;  // no-config context
    // VTK 9.1 needs OpenGL 3.2 core.
    const EGLint ctx_attr[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 2,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    context = eglCreateContext(display, config, EGL_NO_CONTEXT, ctx_attr);
    if (context == EGL_NO_CONTEXT) {
      error = "cannot create an OpenGL 3.2 core context on the EGL display";
      return;
    }
    if (!make_current()) error = "cannot make the EGL context current";
    else unbind();  // bound by each RenderSection, on whichever thread draws
  }
  ~EglContext() {
    // Left alive until exit: VTK objects may release graphics resources from static destructors
    // (on the main thread, outside any section: on_make_current binds the context for them).
  }
  bool make_current() const {
    return eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) == EGL_TRUE;
  }
  void unbind() const { eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT); }
};

EglContext& egl() {
  static EglContext* c = new EglContext();  // never destroyed (see ~EglContext)
  return *c;
}

std::recursive_mutex& render_mutex() {
  static std::recursive_mutex m;
  return m;
}
thread_local int section_depth = 0;  // RenderSections this thread holds

void on_make_current(vtkObject*, unsigned long, void*, void*) { egl().make_current(); }
void on_is_current(vtkObject*, unsigned long, void*, void* call) {
  *static_cast<bool*>(call) = eglGetCurrentContext() == egl().context;
}
void on_yes(vtkObject*, unsigned long, void*, void* call) { *static_cast<int*>(call) = 1; }

}  // namespace

RenderSection::RenderSection() : lock_(render_mutex()) {
  EglContext& c = egl();
  if (!c.error.empty()) throw RenderError("off-screen rendering unavailable: " + c.error);
  if (section_depth == 0 && !c.make_current())
    throw RenderError("off-screen rendering: cannot make the EGL context current");
  ++section_depth;
}

RenderSection::~RenderSection() {
  if (--section_depth == 0) egl().unbind();
}

vtkSmartPointer<vtkGenericOpenGLRenderWindow> make_offscreen_window(int width, int height) {
  const RenderSection section;  // nested in the caller's: the context's checks, and bound here
  auto win = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  auto add = [&](unsigned long event, void (*fn)(vtkObject*, unsigned long, void*, void*)) {
    vtkNew<vtkCallbackCommand> cb;
    cb->SetCallback(fn);
    win->AddObserver(event, cb);
  };
  add(vtkCommand::WindowMakeCurrentEvent, on_make_current);
  add(vtkCommand::WindowIsCurrentEvent, on_is_current);
  add(vtkCommand::WindowSupportsOpenGLEvent, on_yes);
  add(vtkCommand::WindowIsDirectEvent, on_yes);
  win->SetSize(width, height);
  win->SetOffScreenRendering(1);
  win->SetFrameBlitModeToNoBlit();  // there is no default framebuffer: read from VTK's own
  win->SetMultiSamples(0);          // exact colours, and MSAA is slow in software
  win->SetIsDirect(1);
  win->SetSupportsOpenGL(1);
  win->SetReadyForRendering(true);
  win->SetIsCurrent(true);
  win->InitializeFromCurrentContext();
  return win;
}

std::string offscreen_renderer_name() {
  const RenderSection section;
  auto get_string = reinterpret_cast<const unsigned char* (*)(unsigned)>(eglGetProcAddress("glGetString"));
  const unsigned kRenderer = 0x1F01;  // GL_RENDERER
  const unsigned char* s = get_string ? get_string(kRenderer) : nullptr;
  return s ? reinterpret_cast<const char*>(s) : "unknown";
}

}  // namespace chute
