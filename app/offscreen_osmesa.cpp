// OSMesa glue, the only code that knows the offscreen context is OSMesa.
//
// VTK loads GL entry points through GLEW, and Debian's GLEW asks GLX for them
// (glXGetProcAddressARB), which has no display here. So this program exports its own
// glXGetProcAddress/glXGetProcAddressARB, answering with OSMesaGetProcAddress, and a glewInit that
// calls the real one and forgives its GLX-only failures (no GLX display, GLX 1.1): VTK 9.1
// aborts on any glewInit error, and GLX does not apply to an OSMesa context. The executable must
// export these symbols (CMake ENABLE_EXPORTS) and link libOSMesa before VTK. Never link this
// file into the X desktop app. (Mesa 25.1 removed OSMesa: an EGL context would sit beside this.)

#include <dlfcn.h>

#include <cstdio>
#include <stdexcept>
#include <vector>

#include <GL/osmesa.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include "app/offscreen.hpp"
#include "meshio/errors.hpp"

extern "C" {

// GLEW's return codes (GL/glew.h cannot be included beside Mesa's gl.h).
enum : unsigned { kGlewOk = 0, kGlewGlx11Only = 3, kGlewNoGlxDisplay = 4 };

__attribute__((visibility("default"))) void* glXGetProcAddressARB(const unsigned char* name) {
  return reinterpret_cast<void*>(OSMesaGetProcAddress(reinterpret_cast<const char*>(name)));
}
__attribute__((visibility("default"))) void* glXGetProcAddress(const unsigned char* name) {
  return glXGetProcAddressARB(name);
}
__attribute__((visibility("default"))) unsigned glewInit(void) {
  using GlewInit = unsigned (*)(void);
  static const GlewInit real = reinterpret_cast<GlewInit>(dlsym(RTLD_NEXT, "glewInit"));
  if (!real) return 1;  // GLEW_ERROR_NO_GL_VERSION: VTK reports it
  const unsigned r = real();
  return r == kGlewNoGlxDisplay || r == kGlewGlx11Only ? kGlewOk : r;
}
}

namespace meshlit {

struct OffscreenContext::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;
  int width = 0, height = 0;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window;
};

double image_memory_bytes(int width, int height, int samples) {
  // Peak resident memory of meshlit-shot less that of a 64x48 image, measured at 1000^2 to
  // 4000^2 (docs/reliability.md): 45..46.1 bytes a pixel, 68.5..70.3 with multisampling
  // (llvmpipe gives 2, 3 and 4 samples the same buffers; 1 is none). The OSMesa buffer, VTK's
  // colour and depth framebuffers, the read-back RGB and the encoder's copies.
  return (samples > 1 ? 71.0 : 47.0) * double(width) * double(height);
}

namespace {

void check_memory(int width, int height, int samples) {
  const double need = image_memory_bytes(width, height, samples);
  const std::size_t have = available_memory();
  if (have > 0 && need > 0.8 * double(have))
    throw RenderError("a " + std::to_string(width) + "x" + std::to_string(height) + " image" +
                      (samples > 1 ? " with " + std::to_string(samples) + " samples" : "") +
                      " needs about " + std::to_string(std::size_t(need / (1 << 20))) +
                      " MiB; " + std::to_string(have >> 20) + " MiB are available");
}

}  // namespace

OffscreenContext::OffscreenContext(int width, int height, bool compatibility, int samples)
    : impl_(std::make_unique<Impl>()) {
  // clang-format off
  const int core[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                      OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                      OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 2, 0};
  const int compat[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
                        OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, 0};
  // clang-format on
  check_memory(width, height, samples);
  impl_->context = OSMesaCreateContextAttribs(compatibility ? compat : core, nullptr);
  if (!impl_->context)
    throw RenderError(compatibility ? "OSMesa could not create a compatibility-profile context"
                                    : "OSMesa could not create a 3.2 core-profile context");
  impl_->width = width;
  impl_->height = height;
  impl_->buffer.resize(std::size_t(width) * std::size_t(height) * 4);
  if (!OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, width, height))
    throw RenderError("OSMesa could not make its context current");
}

void OffscreenContext::resize(int width, int height, int samples) {
  if (width == impl_->width && height == impl_->height) return;
  check_memory(width, height, samples);
  std::vector<unsigned char> buffer(std::size_t(width) * std::size_t(height) * 4);
  if (!OSMesaMakeCurrent(impl_->context, buffer.data(), GL_UNSIGNED_BYTE, width, height))
    throw RenderError("OSMesa could not make its context current at " + std::to_string(width) +
                      "x" + std::to_string(height));
  impl_->buffer.swap(buffer);  // the old buffer is no longer OSMesa's
  impl_->width = width;
  impl_->height = height;
  if (impl_->window) impl_->window->SetSize(width, height);
}

OffscreenContext::~OffscreenContext() {
  if (impl_->window) impl_->window->Finalize();
  impl_->window = nullptr;
  if (impl_->context) OSMesaDestroyContext(impl_->context);
}

vtkGenericOpenGLRenderWindow* OffscreenContext::window() {
  if (!impl_->window) {
    auto w = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
    w->SetSize(impl_->width, impl_->height);
    w->SetIsDirect(true);
    w->SetSupportsOpenGL(true);
    w->SetIsCurrent(true);  // the context stays current: nothing else renders in this process
    w->SetReadyForRendering(true);
    w->SetOwnContext(false);
    // VTK draws into framebuffers of its own and the image is read from them (GetPixelData of
    // the front buffer reads VTK's display framebuffer). Its last copy, into OSMesa's buffer,
    // is read by nothing here, and llvmpipe builds a shader for that copy at the first frame:
    // about 20 ms of every process (docs/performance.md).
    w->SetFrameBlitModeToNoBlit();
    impl_->window = w;
  }
  return impl_->window;
}

std::string OffscreenContext::gl_version() const {
  const auto* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return v ? v : "";
}

}  // namespace meshlit
