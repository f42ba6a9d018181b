#pragma once
// Off-screen OpenGL for VTK without a display. Debian's VTK 9.1 is built for X only, so the
// program creates its own surfaceless Mesa EGL context (llvmpipe when there is no GPU) and
// hands it to a vtkGenericOpenGLRenderWindow. Works with DISPLAY unset.
#include <mutex>
#include <string>

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkSmartPointer.h>

#include "render_error.hpp"

namespace chute {

// Every piece of code that draws holds a RenderSection. VTK's rendering is not thread-safe (its
// font cache, GLEW's state), and an EGL context is current on one thread at a time: a section
// takes the process-wide render lock and makes the context current on the calling thread, and
// the outermost section of a thread unbinds it again at its end. So pictures may be drawn on any
// thread, one at a time (a demo's panels plot their run folders on worker threads, the demo its
// figure on the main thread; before, the first thread that drew kept the context and every
// later picture on another thread failed). Sections nest on one thread.
class RenderSection {
 public:
  RenderSection();  // RenderError when no context can be made
  ~RenderSection();
  RenderSection(const RenderSection&) = delete;
  RenderSection& operator=(const RenderSection&) = delete;

 private:
  std::unique_lock<std::recursive_mutex> lock_;
};

// A render window of the given size drawing into the process's off-screen context (created on
// first use). Call it, and draw with the window, inside a RenderSection. Throws RenderError when
// no context can be made.
vtkSmartPointer<vtkGenericOpenGLRenderWindow> make_offscreen_window(int width, int height);

// "llvmpipe (LLVM 15.0.6, 256 bits)" etc.; creates the context if needed.
std::string offscreen_renderer_name();

}  // namespace chute
