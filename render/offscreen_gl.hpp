#pragma once
// Off-screen OpenGL for VTK without a display. Debian's VTK 9.1 is built for X only, so the
// program creates its own surfaceless Mesa EGL context (llvmpipe when there is no GPU) and
// hands it to a vtkGenericOpenGLRenderWindow. Works with DISPLAY unset.
#include <string>

#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkSmartPointer.h>

#include "render_error.hpp"

namespace chute {

// A render window of the given size drawing into the process's off-screen context (created on
// first use). Throws RenderError when no context can be made.
vtkSmartPointer<vtkGenericOpenGLRenderWindow> make_offscreen_window(int width, int height);

// "llvmpipe (LLVM 15.0.6, 256 bits)" etc.; creates the context if needed.
std::string offscreen_renderer_name();

}  // namespace chute
