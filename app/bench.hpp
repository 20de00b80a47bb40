#pragma once
// meshlit-bench's measurements, one function a subcommand.

#include <cstddef>
#include <string>

namespace meshlit {

struct BenchOptions {
  std::size_t faces = 1'000'000;
  int runs = 5;
  bool json = false;
  bool irregular = false;
  std::string dir;   // where bench_load writes its files
  std::string only;  // run only the meshlit cases whose name contains this (peers always run)
  int samples = 0;   // render: multisamples
  int items = 120;   // batch: meshes in the list
  std::string size;  // batch: --size for meshlit-shot ("" for its default)
};

int bench_normals(const BenchOptions& o);
int bench_load(const BenchOptions& o);
int bench_render(const BenchOptions& o);
int bench_overlays(const BenchOptions& o);
int bench_pipeline(const BenchOptions& o);
int stock_shot(const std::string& ply, const std::string& out, bool stats);
int bench_batch(const BenchOptions& o);

}  // namespace meshlit
