#include "lighting/vtk_scene.hpp"

#include <csetjmp>
#include <new>
#include <vector>

#include <png.h>
#include <vtkImageData.h>
#include <vtkImageWriter.h>
#include <vtkJPEGWriter.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkRenderWindow.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include "meshio/atomic_file.hpp"
#include "meshio/errors.hpp"
#include "meshio/read.hpp"

namespace meshlit {

namespace {

struct PngOut {
  std::vector<unsigned char> bytes;
};

// libpng's callbacks run inside its C frames: nothing may throw through them, so a failed
// allocation becomes a libpng error, and an error jumps back to encode_png without a word
// (libpng's default error handler would print it first).
[[noreturn]] void png_fail(png_structp p, png_const_charp) {
  png_longjmp(p, 1);
}
void png_quiet(png_structp, png_const_charp) {}
void png_append(png_structp p, png_bytep data, png_size_t n) {
  auto* out = static_cast<PngOut*>(png_get_io_ptr(p));
  bool ok = true;
  try {
    out->bytes.insert(out->bytes.end(), data, data + n);
  } catch (const std::bad_alloc&) {
    ok = false;
  }
  if (!ok) png_fail(p, "out of memory");
}
void png_no_flush(png_structp) {}

// 8-bit RGB or RGBA rows, bottom row first (as VTK holds them), encoded as PNG in memory:
// zlib level 2 and the Up filter only. libpng's default tries all five filters on every row;
// for a render (large flat areas and smooth shading) Up alone is as small (57 against 58 KB at
// 800x600) in less than half the time (4.0 against 9.4 ms; docs/performance.md). False if
// libpng fails (it reports through longjmp, so nothing here may need a destructor).
bool encode_png(const unsigned char* const pixels, const int width, const int height,
                const int components, PngOut& out) {
  png_structp p = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, png_fail, png_quiet);
  if (!p) return false;
  png_infop info = png_create_info_struct(p);
  if (!info) {
    png_destroy_write_struct(&p, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(p))) {
    png_destroy_write_struct(&p, &info);
    return false;
  }
  png_set_write_fn(p, &out, png_append, png_no_flush);
  png_set_compression_level(p, 2);
  png_set_filter(p, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
  png_set_IHDR(p, info, png_uint_32(width), png_uint_32(height), 8,
               components == 4 ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(p, info);
  const std::size_t stride = std::size_t(width) * std::size_t(components);
  for (int y = height - 1; y >= 0; --y)
    png_write_row(p, const_cast<png_bytep>(pixels + std::size_t(y) * stride));
  png_write_end(p, info);
  png_destroy_write_struct(&p, &info);
  return true;
}

vtkSmartPointer<vtkWindowToImageFilter> grab(vtkRenderWindow* window) {
  auto g = vtkSmartPointer<vtkWindowToImageFilter>::New();
  g->SetInput(window);
  g->SetInputBufferTypeToRGB();
  g->ReadFrontBufferOn();  // what the last Render() showed, without rendering again
  g->ShouldRerenderOff();
  g->Update();
  return g;
}
}  // namespace

std::vector<unsigned char> read_rgb(vtkRenderWindow* window) {
  const auto g = grab(window);
  auto* a = vtkUnsignedCharArray::SafeDownCast(g->GetOutput()->GetPointData()->GetScalars());
  return {a->GetPointer(0), a->GetPointer(0) + a->GetNumberOfValues()};
}

bool writable_image_format(const std::string& path) {
  const std::string ext = lowercase_extension(path);
  return ext == "png" || ext == "jpg" || ext == "jpeg";
}

void write_image(vtkImageData* image, const std::string& path) {
  const std::string ext = lowercase_extension(path);
  if (!writable_image_format(path))
    throw InputError(path, "", "cannot write '." + ext + "' images: use .png, .jpg or .jpeg");
  check_output(path);  // a device, FIFO or directory is refused before the work
  // Encoded in memory, then written through AtomicFile: every write checked, nothing partial,
  // and none of VTK's or libpng's own messages about files.
  vtkUnsignedCharArray* bytes = nullptr;
  vtkSmartPointer<vtkImageWriter> writer;
  int dims[3];
  image->GetDimensions(dims);
  auto* scalars = vtkUnsignedCharArray::SafeDownCast(image->GetPointData()->GetScalars());
  const int components = scalars ? scalars->GetNumberOfComponents() : 0;
  if (ext == "png" && scalars && dims[2] == 1 && (components == 3 || components == 4) &&
      scalars->GetNumberOfTuples() == vtkIdType(dims[0]) * dims[1]) {
    PngOut out;
    if (!encode_png(scalars->GetPointer(0), dims[0], dims[1], components, out))
      throw OutputError(path, "libpng could not encode the image");
    write_file_atomically(path, out.bytes.data(), out.bytes.size());
    return;
  }
  if (ext == "png") {  // any other image (not a render): VTK's writer, at the same level
    auto png = vtkSmartPointer<vtkPNGWriter>::New();
    png->SetCompressionLevel(2);
    png->WriteToMemoryOn();
    png->SetInputData(image);
    png->Write();
    bytes = png->GetResult();
    writer = png;
  } else {
    auto jpeg = vtkSmartPointer<vtkJPEGWriter>::New();
    jpeg->SetQuality(95);
    jpeg->WriteToMemoryOn();
    jpeg->SetInputData(image);
    jpeg->Write();
    bytes = jpeg->GetResult();
    writer = jpeg;
  }
  if (writer->GetErrorCode() != 0 || !bytes || bytes->GetNumberOfValues() == 0)
    throw OutputError(path, "VTK could not encode the image");
  write_file_atomically(path, bytes->GetPointer(0), std::size_t(bytes->GetNumberOfValues()));
}

void write_image(vtkRenderWindow* window, const std::string& path) {
  const auto g = grab(window);
  write_image(g->GetOutput(), path);
}

}  // namespace meshlit
