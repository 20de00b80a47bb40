#pragma once
// Internal to meshio: the text cursor meshlit's OBJ, OFF, PLY (header and ASCII body) and
// ASCII STL parsers walk a file with, and its number parsing. Numbers go through
// std::from_chars, which rounds correctly (OpenMesh 9.0's readers parse floats).

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <system_error>

#include "meshio/builder.hpp"
#include "meshio/errors.hpp"

namespace meshlit::detail {

constexpr bool kBigEndianHost = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;

// A position in a text file: the current line [p, line_end) and its number.
class TextCursor {
 public:
  TextCursor(const std::string& bytes, const std::string& path)
      : p_(bytes.data()), end_(bytes.data() + bytes.size()), path_(path) {}

  // Moves to the next line; false at the end of the file.
  // A line ends at "\n", "\r\n" or a lone "\r" (old Mac files), or at the end of the file.
  bool next_line() {
    if (started_) p_ = next_;
    started_ = true;
    if (p_ >= end_) {
      line_end_ = p_ = end_;  // an empty line at the end: at_line_end() holds, nothing is read
      return false;
    }
    ++line_;
    const char* nl = next_of('\n', nl_);
    const char* cr = next_of('\r', cr_);
    line_end_ = std::min(nl, cr);
    next_ = line_end_ == end_ ? end_ : line_end_ + (line_end_ == cr && cr + 1 == nl ? 2 : 1);
    return true;
  }
  // Before the first line: steps over a UTF-8 byte order mark, which some Windows tools
  // write at the start of a text file (Assimp drops it too). Without this the first keyword
  // reads as "\xEF\xBB\xBFv" and its line is lost.
  void skip_byte_order_mark() {
    if (!started_ && end_ - p_ >= 3 && std::memcmp(p_, "\xEF\xBB\xBF", 3) == 0) p_ += 3;
  }
  std::size_t line() const { return line_; }
  Place place() const { return Place{line_, 0}; }

  void skip_space() {
    while (p_ < line_end_ &&
           (*p_ == ' ' || *p_ == '\t' || *p_ == '\r' || *p_ == '\v' || *p_ == '\f'))
      ++p_;
  }
  // At the end of the line's content (a '#' starts a comment in OBJ and OFF).
  bool at_line_end(bool hash_comments = true) {
    skip_space();
    return p_ == line_end_ || (hash_comments && *p_ == '#');
  }
  // The lines with content left after this one (the parsers' note on what they did not read),
  // the first one's place in `first`; moves to the end of the file.
  std::size_t count_content_lines_left(bool hash_comments, std::string& first) {
    std::size_t n = 0;
    while (next_line())
      if (!at_line_end(hash_comments) && n++ == 0) first = place_str();
    return n;
  }
  std::string_view word() {
    skip_space();
    const char* s = p_;
    while (p_ < line_end_ && !std::isspace(static_cast<unsigned char>(*p_))) ++p_;
    return {s, std::size_t(p_ - s)};
  }
  bool peek(char c) {
    skip_space();
    return p_ < line_end_ && *p_ == c;
  }
  bool try_char(char c) {
    if (p_ < line_end_ && *p_ == c) {
      ++p_;
      return true;
    }
    return false;
  }

  double number(const char* what) {
    skip_space();
    const char* s = p_;
    if (s < line_end_ && *s == '+' && s + 1 < line_end_ && s[1] != '-')
      ++s;  // from_chars
            // takes no '+'
    double v = 0;
    auto [q, ec] = std::from_chars(s, line_end_, v);
    if (ec == std::errc::result_out_of_range) {
      // from_chars reports underflow as out of range too: 1e-400 is read as strtod does (0 or
      // a denormal); only a magnitude past double's largest is an error.
      const std::string text(s, q);
      v = std::strtod(text.c_str(), nullptr);
      if (std::isinf(v)) fail(std::string(what) + " is out of the range of a double");
      ec = std::errc();
    }
    if (ec != std::errc() ||
        (q < line_end_ && !std::isspace(static_cast<unsigned char>(*q)) && *q != '#'))
      fail(std::string("expected ") + what + ", found '" + token_here() + "'");
    p_ = q;
    return v;
  }
  // An integer; unless `followed_by_slash_ok` (OBJ corners), the whole token must be one.
  long long integer(const char* what, bool followed_by_slash_ok = false) {
    skip_space();
    const char* s = p_;
    if (s < line_end_ && *s == '+' && s + 1 < line_end_ && s[1] != '-') ++s;
    long long v = 0;
    auto [q, ec] = std::from_chars(s, line_end_, v);
    const bool ends = q == line_end_ || std::isspace(static_cast<unsigned char>(*q)) || *q == '#' ||
                      (followed_by_slash_ok && *q == '/');
    if (ec != std::errc() || !ends)
      fail(std::string("expected ") + what + ", found '" + token_here() + "'");
    p_ = q;
    return v;
  }
  // True when the next character ends a token (a '#' starts a comment, as number() and
  // integer() take it).
  bool at_token_end() const {
    return p_ == line_end_ || std::isspace(static_cast<unsigned char>(*p_)) || *p_ == '#';
  }
  // The next character, without skipping space; '\0' at the end of the line.
  char here() const { return p_ < line_end_ ? *p_ : '\0'; }

  [[noreturn]] void fail(const std::string& cause) const {
    throw InputError(path_, place_str(), cause);
  }
  // "line N", or "" before the first line (an empty file is at fault as a whole).
  std::string place_str() const { return line_ ? "line " + std::to_string(line_) : std::string(); }
  std::string token_here() const {
    const char* s = p_;
    while (s < line_end_ && (*s == ' ' || *s == '\t')) ++s;
    const char* e = s;
    while (e < line_end_ && !std::isspace(static_cast<unsigned char>(*e)) && e - s < 40) ++e;
    return s == e ? std::string("end of line") : std::string(s, e);
  }
  const char* pos() const { return p_; }
  const char* line_end() const { return line_end_; }
  const char* end() const { return end_; }
  // Where the line after the current one starts (end() after the last).
  const char* next_line_start() const { return next_; }

 private:
  const char* p_;
  const char* end_;
  const char* line_end_ = nullptr;
  std::size_t line_ = 0;
  bool started_ = false;
  const std::string& path_;
  const char* next_ = nullptr;  // where the line after this one starts
  // The next '\n' and '\r' at or after p_ (end_ if none), each found once: a file with no
  // '\n' at all is not searched to its end again for every line.
  const char* nl_ = nullptr;
  const char* cr_ = nullptr;
  const char* next_of(char ch, const char*& found) {
    if (!found || found < p_) {
      const void* f = std::memchr(p_, ch, std::size_t(end_ - p_));
      found = f ? static_cast<const char*>(f) : end_;
    }
    return found;
  }
};

}  // namespace meshlit::detail
