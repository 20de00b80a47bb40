#pragma once
// meshlit-shot --batch LIST -o DIR: many images in one process and one GL context, and
// --shard / --jobs to spread a list over processes and machines (docs/performance.md).

#include <cstddef>
#include <string>
#include <vector>

#include "app/shot_item.hpp"

namespace meshlit {

struct BatchItem {
  std::string path;  // as LIST names it, relative to LIST's folder (absolute kept)
  std::string out;   // DIR/<stem>.png, <stem>-2.png ... for stems seen before, in LIST order
  bool scene = false;  // a .json scene, else a mesh
};

// The longest line a LIST may hold: PATH_MAX.
constexpr std::size_t kMaxListLine = 4096;

// LIST's items: one path a line; blank lines and lines starting with '#' skipped, spaces around
// a path and a CR before the newline dropped. InputError naming LIST (and "line N") when it
// cannot be read, is not a regular file, or has a line that is not UTF-8 or is too long.
std::vector<BatchItem> read_batch_list(const std::string& list, const std::string& dir);

// --shard K/N: every N-th item from the K-th (1-based).
struct Shard {
  int k = 1, n = 1;
  bool has(std::size_t index) const { return int(index % std::size_t(n)) == k - 1; }
};
// "K/N" in plain digits with 1 <= K <= N <= 100000.
bool parse_shard(const std::string& text, Shard& shard);

// -o DIR made if missing (as mkdir -p), OutputError when it cannot be or is not a folder.
void make_output_dir(const std::string& dir);

// Renders the shard's items in this process, each through render_shot with one ShotRenderer.
// A failing item prints its line and the rest go on. Prints the summary on stderr, or with
// report_fd >= 0 (a --jobs worker) writes "RENDERED FAILED PROGRAMS\n" there instead.
// Returns 0, or kExitBadInput when any item failed.
int run_batch(const ShotOptions& o, const std::vector<BatchItem>& items, Shard shard,
              int report_fd);

// --jobs N: N workers, each this program again with argv (less --jobs) and --shard k/N; one
// summary; 0, or kExitBadInput when any item failed or a worker did not finish.
int run_jobs(int argc, char** argv, const std::vector<BatchItem>& items, int jobs);

}  // namespace meshlit
