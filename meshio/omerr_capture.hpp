#pragma once
// Internal to meshio: OpenMesh's messages caught while it works, for the error a user sees.

#include <iostream>
#include <sstream>
#include <string>

#include <OpenMesh/Core/System/omstream.hh>

namespace meshlit::detail {

// OpenMesh reports problems only on omerr(), which writes to std::cerr: capture them while
// it reads by lending std::cerr another buffer. (omerr()'s own connect/disconnect leak.)
class OmerrCapture {
 public:
  OmerrCapture() : old_(std::cerr.rdbuf(text_.rdbuf())) {}
  ~OmerrCapture() {
    omerr().flush();
    std::cerr.rdbuf(old_);
  }
  std::string first_line() {
    omerr().flush();
    std::string s = text_.str(), line;
    std::istringstream in(s);
    while (std::getline(in, line))
      if (!line.empty()) return line;
    return {};
  }

 private:
  std::ostringstream text_;
  std::streambuf* old_;
};

}  // namespace meshlit::detail
