// meshlit-shot --batch: the list, the shards, one process's items, and --jobs' workers.

#include "app/shot_batch.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <csignal>
#include <map>
#include <set>

#include "app/tool_main.hpp"
#include "meshio/read.hpp"

namespace meshlit {
namespace fs = std::filesystem;

namespace {

// Well-formed UTF-8 (no overlong forms, surrogates or code points past U+10FFFF), and no NUL,
// which no path can hold.
bool valid_utf8(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const unsigned char c = s[i];
    if (c == 0) return false;
    int more = 0;
    unsigned min = 0, cp = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xe0) == 0xc0) {
      more = 1, min = 0x80, cp = c & 0x1f;
    } else if ((c & 0xf0) == 0xe0) {
      more = 2, min = 0x800, cp = c & 0x0f;
    } else if ((c & 0xf8) == 0xf0) {
      more = 3, min = 0x10000, cp = c & 0x07;
    } else {
      return false;
    }
    if (i + more >= s.size()) return false;
    for (int k = 1; k <= more; ++k) {
      const unsigned char d = s[i + k];
      if ((d & 0xc0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3f);
    }
    if (cp < min || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return false;
    i += more + 1;
  }
  return true;
}

std::string trimmed(const std::string& s) {
  const std::size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

void write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // the parent counts a worker that reports nothing as failed
    done += std::size_t(n);
  }
}

void summary(int rendered, int failed, int programs) {
  std::fprintf(stderr, "meshlit-shot: %d rendered, %d failed, %d shader program%s built\n",
               rendered, failed, programs, programs == 1 ? "" : "s");
}

}  // namespace

std::vector<BatchItem> read_batch_list(const std::string& list, const std::string& dir) {
  // A list of paths is small; 16 MiB, as for scenes, bounds what a wrong file costs.
  const std::string text = read_file_bytes(list, std::size_t(16) << 20);
  const fs::path base = fs::path(list).parent_path();
  std::vector<BatchItem> items;
  std::set<std::string> names;
  std::map<std::string, int> next_suffix;  // per stem: where the search for a free name goes on
  std::size_t at = 0;
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) at = 3;  // a UTF-8 byte order mark is not a path
  for (int line = 1; at < text.size(); ++line) {
    // Lines end in LF, CRLF or a lone CR (old Mac files), as in the mesh formats' text.
    std::size_t end = text.find_first_of("\r\n", at);
    if (end == std::string::npos) end = text.size();
    const std::string raw = text.substr(at, end - at);
    at = end + (text.compare(end, 2, "\r\n") == 0 ? 2 : 1);
    const std::string place = "line " + std::to_string(line);
    if (raw.size() > kMaxListLine)
      throw InputError(list, place,
                       "is " + std::to_string(raw.size()) + " bytes long, more than the " +
                           std::to_string(kMaxListLine) + " a path can be");
    if (!valid_utf8(raw)) throw InputError(list, place, "is not valid UTF-8");
    const std::string path = trimmed(raw);
    if (path.empty() || path[0] == '#') continue;
    BatchItem item;
    item.path = fs::path(path).is_absolute() ? path : (base / path).string();
    item.scene = lowercase_extension(path) == "json";
    std::string stem = fs::path(path).stem().string();
    if (stem.empty()) stem = "item";
    // Each stem remembers its next suffix, so 20000 lines of one name take no longer than
    // 20000 names (the search from -2 every time took 27 s).
    std::string name = stem;
    int& k = next_suffix.try_emplace(stem, 2).first->second;
    while (!names.insert(name).second) name = stem + "-" + std::to_string(k++);
    item.out = (fs::path(dir) / (name + ".png")).string();
    items.push_back(std::move(item));
  }
  return items;
}

bool parse_shard(const std::string& text, Shard& shard) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) return false;
  auto whole = [](const std::string& digits, int& out) {
    if (digits.empty() || digits.size() > 6) return false;
    out = 0;
    for (const char c : digits) {
      if (c < '0' || c > '9') return false;
      out = 10 * out + (c - '0');
    }
    return true;
  };
  Shard s;
  if (!whole(text.substr(0, slash), s.k) || !whole(text.substr(slash + 1), s.n)) return false;
  if (!(s.k >= 1 && s.k <= s.n && s.n <= 100000)) return false;
  shard = s;
  return true;
}

void make_output_dir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(dir, "cannot create the folder: " + ec.message());
}

int run_batch(const ShotOptions& o, const std::vector<BatchItem>& items, Shard shard,
              int report_fd) {
  ShotRenderer renderer;
  int rendered = 0, failed = 0;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (!shard.has(i)) continue;
    const BatchItem& b = items[i];
    // As the single call `meshlit-shot MESH [--scene S] ...` or `meshlit-shot --scene SCENE ...`.
    const ShotItem item{b.scene ? "" : b.path, b.scene ? b.path : o.scene_path, b.out};
    const int code =
        report_errors("meshlit-shot", [&] { return render_shot(o, item, renderer); });
    (code == kExitOk ? rendered : failed) += 1;
  }
  const int programs = renderer.program_builds();
  if (report_fd >= 0)
    write_all(report_fd, std::to_string(rendered) + " " + std::to_string(failed) + " " +
                             std::to_string(programs) + "\n");
  else
    summary(rendered, failed, programs);
  return failed > 0 ? int(kExitBadInput) : int(kExitOk);
}

int run_jobs(int argc, char** argv, const std::vector<BatchItem>& items, int jobs) {
  const int n = std::max(1, std::min<int>(jobs, int(items.size())));
  // The worker's command line: this one without --jobs.
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--jobs" || a == "--report-fd") {
      ++i;
      continue;
    }
    if (a.rfind("--jobs=", 0) == 0 || a.rfind("--report-fd=", 0) == 0) continue;
    args.push_back(a);
  }
  struct Worker {
    pid_t pid = -1;
    int fd = -1;
    std::string report;
  };
  std::vector<Worker> workers(static_cast<std::size_t>(n));
  std::fflush(nullptr);
  // Workers already started are stopped and reaped before an error is thrown: none goes on
  // writing into DIR after this process has said it failed.
  auto give_up = [&](const char* what) {
    const std::string cause = std::string("cannot start a worker: ") + what + ": " +
                              std::strerror(errno);
    for (Worker& w : workers)
      if (w.pid > 0) {
        kill(w.pid, SIGTERM);
        while (waitpid(w.pid, nullptr, 0) < 0 && errno == EINTR) {
        }
        close(w.fd);
      }
    throw RenderError(cause);
  };
  for (int k = 1; k <= n; ++k) {
    int p[2];
    if (pipe2(p, O_CLOEXEC) != 0) give_up("pipe");
    const pid_t pid = fork();
    if (pid < 0) {
      close(p[0]);
      close(p[1]);
      give_up("fork");
    }
    if (pid == 0) {
      const int report = dup(p[1]);  // the one descriptor the worker keeps across exec
      std::vector<std::string> a = args;
      a.insert(a.end(), {"--shard", std::to_string(k) + "/" + std::to_string(n), "--report-fd",
                         std::to_string(report)});
      std::vector<char*> v{argv[0]};
      for (std::string& s : a) v.push_back(s.data());
      v.push_back(nullptr);
      execv("/proc/self/exe", v.data());
      std::fprintf(stderr, "meshlit-shot: cannot start a worker: %s\n", std::strerror(errno));
      _exit(kExitOther);
    }
    close(p[1]);
    workers[std::size_t(k - 1)] = {pid, p[0], ""};
  }
  int rendered = 0, failed = 0, programs = 0;
  bool lost = false;
  for (int k = 1; k <= n; ++k) {
    Worker& w = workers[std::size_t(k - 1)];
    char buffer[256];
    for (ssize_t got; (got = read(w.fd, buffer, sizeof buffer)) != 0;) {
      if (got < 0 && errno == EINTR) continue;
      if (got < 0) break;
      w.report.append(buffer, std::size_t(got));
    }
    close(w.fd);
    int status = 0;
    while (waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
    }
    int r = 0, f = 0, b = 0;
    const bool ended_well =
        WIFEXITED(status) && (WEXITSTATUS(status) == kExitOk || WEXITSTATUS(status) == kExitBadInput);
    if (ended_well && std::sscanf(w.report.c_str(), "%d %d %d", &r, &f, &b) == 3) {
      rendered += r;
      failed += f;
      programs += b;
    } else {
      // It reported nothing, or crashed after reporting (killed, or it could not start): its
      // items are not known to be written.
      lost = true;
      const Shard shard{k, n};
      for (std::size_t i = 0; i < items.size(); ++i) failed += shard.has(i) ? 1 : 0;
      if (WIFSIGNALED(status))
        std::fprintf(stderr, "meshlit-shot: worker %d/%d ended by signal %d; its items count as failed\n",
                     k, n, WTERMSIG(status));
      else
        std::fprintf(stderr, "meshlit-shot: worker %d/%d exited %d; its items count as failed\n",
                     k, n, WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    }
  }
  summary(rendered, failed, programs);
  return failed > 0 || lost ? int(kExitBadInput) : int(kExitOk);
}

}  // namespace meshlit
