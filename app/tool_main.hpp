#pragma once
// The one place where a command's errors become its exit code (README: exit codes).
//   0 ok, 2 usage (bad flags; --help exits 0), 3 bad input (a mesh or scene file), 4 rendering
//   failed, 1 other (among it an output that cannot be written: OutputError).
// Every failure prints one line on stderr: "TOOL: FILE:PLACE: CAUSE".

#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "meshio/errors.hpp"

namespace meshlit {

// "WxH" with W and H whole numbers 1..16384 in plain digits (no sign, space or other text):
// sscanf's %d took "4294967360x48" as 64x48 and " 64x 48" as 64x48.
inline bool parse_size(const std::string& text, int& width, int& height) {
  const std::size_t x = text.find('x');
  if (x == std::string::npos) return false;
  auto whole = [](const std::string& digits, int& out) {
    if (digits.empty() || digits.size() > 5) return false;
    int v = 0;
    for (const char c : digits) {
      if (c < '0' || c > '9') return false;
      v = 10 * v + (c - '0');
    }
    out = v;
    return v >= 1 && v <= 16384;
  };
  int w = 0, h = 0;
  if (!whole(text.substr(0, x), w) || !whole(text.substr(x + 1), h)) return false;
  width = w;
  height = h;
  return true;
}

// CLI11's Range lets NaN through (every comparison with it is false): a finite number in
// [lo, hi].
inline CLI::Validator finite_range(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(text, v) || !(v >= lo && v <= hi))
          return "expected a number from " + CLI::detail::to_string(lo) + " to " +
                 CLI::detail::to_string(hi) + ", got " + text;
        return {};
      },
      "[" + CLI::detail::to_string(lo) + " - " + CLI::detail::to_string(hi) + "]");
}

// Runs `body` and turns what it throws into the one line and the exit code above. Also what
// meshlit-shot --batch runs each item through, so that an item fails with the same line a
// single call prints. Each line goes out in one write, whole beside other processes' lines
// (meshlit-shot --jobs' workers share the terminal).
template <class Body>
int report_errors(const std::string& name, Body body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::cerr << (name + ": " + e.what() + "\n");
    return kExitBadInput;
  } catch (const RenderError& e) {
    std::cerr << (name + ": rendering failed: " + e.what() + "\n");
    return kExitRenderFailed;
  } catch (const OutputError& e) {
    std::cerr << (name + ": " + e.what() + "\n");
    return kExitOther;
  } catch (const std::exception& e) {
    std::cerr << (name + ": " + e.what() + "\n");
    return kExitOther;
  }
}

template <class Body>
int tool_main(CLI::App& app, int argc, char** argv, Body body) {
  const std::string name = app.get_name();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    std::cerr << name << ": " << e.what() << " (see --help)\n";
    return kExitUsage;
  }
  return report_errors(name, body);
}

}  // namespace meshlit
