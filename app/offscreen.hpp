#pragma once
// An offscreen OpenGL context for VTK, with no X server: OSMesa (Mesa's llvmpipe) today, the one
// place that knows it. Debian's VTK 9.1 is built for X only, so the program that renders
// offscreen owns the context and hands VTK a vtkGenericOpenGLRenderWindow on it.

#include <memory>
#include <string>

class vtkGenericOpenGLRenderWindow;

namespace meshlit {

// The peak memory an image of width x height pixels drawn with `samples` multisamples takes,
// rendered and written, in bytes: measured, 47 bytes a pixel, 71 with 2..4 samples.
double image_memory_bytes(int width, int height, int samples);

class OffscreenContext {
 public:
  // A core-profile context (3.2 or later) with a width x height RGBA buffer, made current.
  // Throws RenderError naming what failed, or when the image would need more than 80 % of the
  // memory available (image_memory_bytes; `samples`: the multisamples it will be drawn with).
  // `compatibility`: a compatibility-profile context instead, with the fixed-function
  // pipeline (for the independent check in the tests).
  OffscreenContext(int width, int height, bool compatibility = false, int samples = 0);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  // A new width x height buffer for the same context (and its window): a batch keeps one
  // context, and with it VTK's compiled shader programs, across images of different sizes.
  // The same memory check as the constructor; a no-op at the current size.
  void resize(int width, int height, int samples = 0);

  // A VTK window drawing into this context (created on first use, owned here). It renders into
  // VTK's own framebuffers and leaves the context's buffer alone (no blit at the end of a
  // frame): read its image with GetPixelData or vtkWindowToImageFilter, front buffer.
  vtkGenericOpenGLRenderWindow* window();
  std::string gl_version() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace meshlit
