#include "lighting/vtk_scene.hpp"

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
  if (ext == "png") {
    auto png = vtkSmartPointer<vtkPNGWriter>::New();
    // zlib level 2, not VTK's 5: an 800x600 render encodes in 9.5 ms instead of 12.8 ms for
    // 57 KB instead of 42 KB (meshlit-bench pipeline prints every level; docs/performance.md).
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
