// meshlit-bench batch: many meshes of mixed formats and sizes to PNGs, a loop of single
// meshlit-shot calls against one meshlit-shot --batch (and --batch --jobs 2), each measured
// as whole processes, wall clock, in the same run. The meshes are made by meshlit-gen, in a
// temporary folder removed afterwards.

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/bench.hpp"
#include "meshio/errors.hpp"
#include "meshio/generators.hpp"

extern char** environ;

namespace meshlit {
namespace fs = std::filesystem;

namespace {

// Runs the command as a process of its own and waits; its exit code, or -1.
int run(const std::vector<std::string>& command) {
  std::vector<char*> argv;
  for (const std::string& a : command) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

double seconds(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

int bench_batch(const BenchOptions& o) {
  const fs::path tools = fs::read_symlink("/proc/self/exe").parent_path();
  const std::string gen = (tools / "meshlit-gen").string(), shot = (tools / "meshlit-shot").string();
  char pattern[] = "meshlit-bench-batch-XXXXXX";
  const std::string tmpl = ((o.dir.empty() ? fs::path("/tmp") : fs::path(o.dir)) / pattern).string();
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  if (!mkdtemp(name.data())) throw OutputError(tmpl, "cannot create the folder");
  const fs::path dir(name.data());

  // Face counts spread evenly on a log scale from 100 to 100k; the formats and surfaces cycle.
  const int n = std::max(2, o.items);
  const char* formats[] = {"obj", "ply", "stl", "off"};
  const Surface surfaces[] = {Surface::torus, Surface::uvsphere, Surface::torus};
  std::ofstream list(dir / "list.txt");
  std::vector<std::string> stems;
  std::size_t total_faces = 0;
  for (int i = 0; i < n; ++i) {
    const double faces = 100 * std::pow(1000.0, double(i) / (n - 1));
    const Surface s = surfaces[i % 3];
    const int res = resolution_for_faces(s, std::size_t(faces));
    const std::string stem = "m" + std::to_string(i);
    const std::string file = stem + "." + formats[i % 4];
    if (run({gen, to_string(s), "--resolution", std::to_string(res), "-o", (dir / file).string()}) != 0)
      throw OutputError((dir / file).string(), "meshlit-gen could not write it");
    total_faces += std::size_t(faces);
    list << file << "\n";
    stems.push_back(stem);
  }
  list.close();

  std::vector<std::string> flags;
  if (!o.size.empty()) flags = {"--size", o.size};
  struct Row {
    std::string name;
    double s;
  };
  std::vector<Row> rows;
  auto add = [&](const std::string& what, double s) {
    rows.push_back({what, s});
    if (o.json)
      std::printf("%s\n", nlohmann::json{{"bench", "batch"}, {"case", what}, {"s", s}, {"items", n}}
                              .dump()
                              .c_str());
  };
  auto best = [&](auto&& work) {  // the fastest of o.runs runs (whole processes, wall clock)
    double b = 1e300;
    for (int r = 0; r < std::max(1, o.runs); ++r) {
      const auto t = std::chrono::steady_clock::now();
      work();
      b = std::min(b, seconds(t));
    }
    return b;
  };
  int failures = 0;
  fs::create_directories(dir / "single");
  add("loop of single meshlit-shot calls", best([&] {
        std::ifstream in(dir / "list.txt");
        std::string file;
        for (int i = 0; std::getline(in, file); ++i) {
          std::vector<std::string> c{shot, (dir / file).string(), "-o",
                                     (dir / "single" / (stems[std::size_t(i)] + ".png")).string()};
          c.insert(c.end(), flags.begin(), flags.end());
          failures += run(c) != 0;
        }
      }));
  for (const char* jobs : {"1", "2"}) {
    const std::string out = (dir / (std::string("batch-") + jobs)).string();
    std::vector<std::string> c{shot, "--batch", (dir / "list.txt").string(), "-o", out, "--jobs", jobs};
    c.insert(c.end(), flags.begin(), flags.end());
    add(std::string("meshlit-shot --batch") + (jobs[0] == '1' ? "" : " --jobs 2"),
        best([&] { failures += run(c) != 0; }));
  }
  // The batch's images are the single calls', byte for byte.
  int same = 0;
  for (const std::string& stem : stems) {
    const std::string single = bytes_of(dir / "single" / (stem + ".png"));
    same += !single.empty() && single == bytes_of(dir / "batch-1" / (stem + ".png")) &&
            single == bytes_of(dir / "batch-2" / (stem + ".png"));
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
  if (!o.json) {
    std::printf(
        "batch: %d meshes (obj, ply, stl, off; 100 to 100k faces, %zu in all) to PNG at %s, "
        "whole processes, wall clock, best of %d (s)\n",
        n, total_faces, o.size.empty() ? "800x600" : o.size.c_str(), std::max(1, o.runs));
    for (const Row& r : rows) std::printf("  %-40s %8.2f\n", r.name.c_str(), r.s);
    std::printf("ratios (loop / batch; goal >= 4)\n");
    for (std::size_t i = 1; i < rows.size(); ++i)
      std::printf("  %-40s %8.1f\n", rows[i].name.c_str(), rows[0].s / rows[i].s);
    std::printf("images identical to the single calls': %d of %d\n", same, n);
  }
  if (failures || same != n) {
    std::fprintf(stderr, "meshlit-bench: batch: %d runs failed, %d of %d images differ\n", failures,
                 n - same, n);
    return 1;
  }
  return 0;
}

}  // namespace meshlit
