// meshlit-bench pipeline: start to PNG as whole processes, meshlit-shot against VTK's stock
// pipeline doing equal work (read, normals, one frame, PNG, nothing else), alternating runs,
// medians of wall time and of peak memory (max RSS). Then each side's stages, from one more
// run each with its stage times printed.
//
// meshlit-bench stock-shot PLY OUT.png [--stats] is the stock side: vtkPLYReader,
// vtkPolyDataNormals (point normals, no splitting, no consistency pass), the stock
// vtkPolyDataMapper with VTK's own lighting, OSMesa through the same glue, and
// vtkWindowToImageFilter + vtkPNGWriter, as VTK's users write it.

#include <malloc.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <spawn.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <vtkActor.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkPLYReader.h>
#include <vtkPNGReader.h>
#include <vtkUnsignedCharArray.h>
#include <vtkPNGWriter.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkWindowToImageFilter.h>
#include <nlohmann/json.hpp>

#include "app/bench.hpp"
#include "app/offscreen.hpp"
#include "meshio/generators.hpp"
#include "meshio/normals.hpp"
#include "meshio/write.hpp"

extern char** environ;

namespace meshlit {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

struct Run {
  double wall_ms = 0;
  double max_rss_mib = 0;
  std::string out;  // its standard output
};

// Runs argv as a process of its own, its standard output captured; wall clock from spawn to
// reaped, peak memory from the kernel's accounting of that child.
Run run(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  int pipe_fd[2];
  if (pipe(pipe_fd) != 0) throw std::runtime_error("pipe failed");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], 1);
  posix_spawn_file_actions_addclose(&actions, pipe_fd[0]);
  const auto t0 = Clock::now();
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) != 0)
    throw std::runtime_error("cannot start " + args[0]);
  posix_spawn_file_actions_destroy(&actions);
  close(pipe_fd[1]);
  Run r;
  char buf[4096];
  for (ssize_t n; (n = read(pipe_fd[0], buf, sizeof buf)) > 0;) r.out.append(buf, std::size_t(n));
  close(pipe_fd[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  r.wall_ms = ms_since(t0);
  r.max_rss_mib = double(usage.ru_maxrss) / 1024.0;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(args[0] + " failed on " + args[1]);
  return r;
}

// A child's max RSS as wait4 reports it is never below the spawning process's own peak: the
// child of posix_spawn shares this process's memory until its exec, and exec folds the
// high-water mark of the memory it leaves into the child's. With the 1M mesh it had written
// still held, this bench's peak (299 MiB) hid both sides' figures. So the mesh is dropped
// before the runs, its pages handed back and this process's high-water mark reset to its
// resident size (Linux's clear_refs "5"), which is returned: the least a child's figure reads.
double reset_peak_memory() {
  malloc_trim(0);
  std::ofstream("/proc/self/clear_refs") << "5";
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;  // kB
  return 0;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The floor of each stage, for docs/performance.md: what it could cost at the least.
void floors(const std::string& ply, const std::string& png_in, int runs) {
  auto best = [&](auto&& f) {
    double b = 1e300;
    for (int k = 0; k < runs; ++k) {
      const auto t0 = Clock::now();
      f();
      b = std::min(b, ms_since(t0));
    }
    return b;
  };
  std::string bytes;
  const double read_ms = best([&] {
    std::FILE* f = std::fopen(ply.c_str(), "rb");
    bytes.assign(std::size_t(fs::file_size(ply)), '\0');
    if (std::fread(bytes.data(), 1, bytes.size(), f) != bytes.size()) throw std::runtime_error(ply);
    std::fclose(f);
  });
  // The PLY meshlit-bench writes: double x, y, z, then a uchar count and uint indices a face.
  std::size_t nv = 0, nf = 0;
  std::sscanf(bytes.c_str() + bytes.find("element vertex"), "element vertex %zu", &nv);
  std::sscanf(bytes.c_str() + bytes.find("element face"), "element face %zu", &nf);
  const std::size_t body = bytes.find("end_header\n") + 11;
  std::vector<float> xyz(3 * nv);
  std::vector<std::uint32_t> tri(3 * nf);
  const double parse_ms = best([&] {
    const char* p = bytes.data() + body;
    for (std::size_t i = 0; i < 3 * nv; ++i, p += 8) {
      double d;
      std::memcpy(&d, p, 8);
      xyz[i] = float(d);
    }
    for (std::size_t f = 0; f < nf; ++f) {
      if (std::uint8_t(*p) != 3) throw std::runtime_error("not a triangle");
      std::memcpy(&tri[3 * f], p + 1, 12);
      p += 13;
    }
  });
  std::vector<float> normal(3 * nv);
  const double normals_ms = best([&] {  // unnormalized face normals summed, then normalized
    std::fill(normal.begin(), normal.end(), 0.f);
    for (std::size_t f = 0; f < nf; ++f) {
      const float* a = &xyz[3 * tri[3 * f]];
      const float* b = &xyz[3 * tri[3 * f + 1]];
      const float* c = &xyz[3 * tri[3 * f + 2]];
      const float u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
      const float v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      const float n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                          u[0] * v[1] - u[1] * v[0]};
      for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j) normal[3 * tri[3 * f + k] + j] += n[j];
    }
    for (std::size_t i = 0; i < nv; ++i) {
      float* n = &normal[3 * i];
      const float l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      if (l > 0)
        for (int j = 0; j < 3; ++j) n[j] /= l;
    }
  });
  std::printf("  floors: file read %.1f ms, bare parse %.1f ms, flat normals loop %.1f ms\n",
              read_ms, parse_ms, normals_ms);
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(png_in.c_str());
  reader->Update();
  std::printf("  PNG encode of the 800x600 render, by zlib level:");
  for (int level = 0; level <= 9; ++level) {
    std::size_t size = 0;
    const double ms = best([&] {
      vtkNew<vtkPNGWriter> w;
      w->WriteToMemoryOn();
      w->SetCompressionLevel(level);
      w->SetInputData(reader->GetOutput());
      w->Write();
      size = std::size_t(w->GetResult()->GetNumberOfTuples());
    });
    std::printf(" %d: %.1f ms %.0f KB%s", level, ms, size / 1024.0, level < 9 ? "," : "\n");
  }
}

}  // namespace

int stock_shot(const std::string& ply, const std::string& out, bool stats) {
  const auto start = Clock::now();
  auto t = Clock::now();
  vtkNew<vtkPLYReader> reader;
  reader->SetFileName(ply.c_str());
  reader->Update();
  const double read_ms = ms_since(t);
  t = Clock::now();
  vtkNew<vtkPolyDataNormals> normals;
  normals->SetInputConnection(reader->GetOutputPort());
  normals->SplittingOff();
  normals->ConsistencyOff();
  normals->Update();
  const double normals_ms = ms_since(t);
  t = Clock::now();
  OffscreenContext context(800, 600);
  vtkGenericOpenGLRenderWindow* window = context.window();
  window->SetMultiSamples(0);
  // The glue's window, as meshlit-shot's: no copy of the frame into OSMesa's buffer, which VTK
  // makes by default and neither side reads (equal work: the copy is the glue's, not the
  // pipeline's; docs/performance.md has both sides with it as well).
  vtkNew<vtkRenderer> renderer;
  window->AddRenderer(renderer);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(normals->GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->SetDiffuseColor(0.8, 0.8, 0.8);
  renderer->AddActor(actor);
  renderer->ResetCamera();
  const double context_ms = ms_since(t);
  t = Clock::now();
  window->Render();
  const double first_ms = ms_since(t);
  t = Clock::now();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->ReadFrontBufferOff();
  vtkNew<vtkPNGWriter> png;
  png->SetInputConnection(grab->GetOutputPort());
  png->SetFileName(out.c_str());
  png->Write();
  const double png_ms = ms_since(t);
  if (stats)
    std::printf("%s\n", nlohmann::json{{"read_ms", read_ms},
                                       {"normals_ms", normals_ms},
                                       {"context_ms", context_ms},
                                       {"first_frame_ms", first_ms},
                                       {"png_ms", png_ms},
                                       {"total_ms", ms_since(start)}}
                            .dump()
                            .c_str());
  return 0;
}

int bench_pipeline(const BenchOptions& o) {
  const fs::path self = fs::read_symlink("/proc/self/exe");
  const std::string shot = (self.parent_path() / "meshlit-shot").string();
  const std::string dir = o.dir.empty() ? "/tmp" : o.dir;
  std::printf(
      "start to PNG, whole processes, 800x600, no multisampling; medians of %d alternating runs\n"
      "%-8s %12s %12s %7s %12s %12s %7s\n",
      o.runs, "faces", "meshlit ms", "stock ms", "ratio", "meshlit MiB", "stock MiB", "ratio");
  for (std::size_t faces : {std::size_t(20000), o.faces}) {
    const int res = resolution_for_faces(Surface::torus, faces);
    std::size_t face_count = 0;
    std::string tag, ply;
    {
      const LoadedMesh mesh =
          as_loaded(make_surface({Surface::torus, res, false, 1}).mesh, "torus");
      face_count = mesh.mesh.n_faces();
      tag = std::to_string(face_count / 1000) + "k";
      ply = dir + "/meshlit-bench-pipeline-" + tag + ".ply";
      write_mesh_file(ply, mesh, face_table(mesh.mesh), nullptr);  // binary, no normals
    }
    const double own_mib = reset_peak_memory();
    const std::vector<std::string> ours = {shot, ply, "--size", "800x600", "-o",
                                           dir + "/meshlit-bench-pipeline-meshlit.png"};
    const std::vector<std::string> stock = {self.string(), "stock-shot", ply,
                                            dir + "/meshlit-bench-pipeline-stock.png"};
    run(ours);  // the files into the page cache, the libraries too
    run(stock);
    std::vector<double> ow, sw, orss, srss;
    for (int k = 0; k < o.runs; ++k) {
      const Run a = run(ours), b = run(stock);
      ow.push_back(a.wall_ms);
      orss.push_back(a.max_rss_mib);
      sw.push_back(b.wall_ms);
      srss.push_back(b.max_rss_mib);
    }
    const double mo = median(ow), ms = median(sw), ro = median(orss), rs = median(srss);
    std::printf("%-8s %12.1f %12.1f %7.2f %12.1f %12.1f %7.2f   (this bench's own peak at the "
                "spawns: %.1f MiB)\n",
                tag.c_str(), mo, ms, mo / ms, ro, rs, ro / rs, own_mib);
    std::vector<std::string> ours_stats = ours, stock_stats = stock;
    ours_stats.push_back("--stats");
    stock_stats.push_back("--stats");
    std::printf("  stages, meshlit-shot --stats: %s", run(ours_stats).out.c_str());
    std::printf("  stages, stock-shot --stats:   %s", run(stock_stats).out.c_str());
    floors(ply, dir + "/meshlit-bench-pipeline-meshlit.png", o.runs);
    if (o.json)
      std::printf("%s\n", nlohmann::json{{"bench", "pipeline"},
                                         {"faces", face_count},
                                         {"meshlit_ms", mo},
                                         {"stock_ms", ms},
                                         {"meshlit_max_rss_mib", ro},
                                         {"stock_max_rss_mib", rs}}
                              .dump()
                              .c_str());
  }
  return 0;
}

}  // namespace meshlit
