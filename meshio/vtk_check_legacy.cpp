// The structural check of legacy .vtk files before VTK 9.1 reads them (vtk_check.hpp). No
// VTK here: the rules restate what vtkDataReader / vtkPolyDataReader do with the bytes, so that
// only a file whose every count is backed by its bytes gets there.

#include "meshio/vtk_check.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "meshio/errors.hpp"
#include "meshio/vtk_check_common.hpp"

namespace meshlit::detail {
namespace {

using namespace vtk_check;

// ------------------------------------------------------------------ legacy .vtk

// vtkDataReader::ReadArray's data types, matched as it matches them (lowercased, by prefix, in
// this order), with their size in a binary file.
enum class Kind { Bit, Char, UChar, Short, UShort, IdType, Int, UInt, Long, ULong, I64, U64,
                  Float, Double, String, Variant, Unknown };
Kind kind_of(const std::string& type) {
  const std::string t = lower(type);
  if (starts(t, "bit")) return Kind::Bit;
  if (t == "char" || t == "signed_char") return Kind::Char;
  if (starts(t, "unsigned_char")) return Kind::UChar;
  if (starts(t, "short")) return Kind::Short;
  if (starts(t, "unsigned_short")) return Kind::UShort;
  if (starts(t, "vtkidtype")) return Kind::IdType;  // written and read as 4-byte int
  if (starts(t, "int")) return Kind::Int;
  if (starts(t, "unsigned_int")) return Kind::UInt;
  if (starts(t, "long")) return Kind::Long;
  if (starts(t, "unsigned_long")) return Kind::ULong;
  if (starts(t, "vtktypeint64")) return Kind::I64;
  if (starts(t, "vtktypeuint64")) return Kind::U64;
  if (starts(t, "float")) return Kind::Float;
  if (starts(t, "double")) return Kind::Double;
  if (starts(t, "string") || starts(t, "utf8_string")) return Kind::String;
  if (starts(t, "variant")) return Kind::Variant;
  return Kind::Unknown;
}
unsigned size_of(Kind k) {
  switch (k) {
    case Kind::Char: case Kind::UChar: return 1;
    case Kind::Short: case Kind::UShort: return 2;
    case Kind::IdType: case Kind::Int: case Kind::UInt: case Kind::Float: return 4;
    default: return 8;
  }
}
bool is_integer(Kind k) {
  return k != Kind::Float && k != Kind::Double && k != Kind::String && k != Kind::Variant &&
         k != Kind::Unknown && k != Kind::Bit;
}
bool is_signed(Kind k) {
  return k == Kind::Char || k == Kind::Short || k == Kind::IdType || k == Kind::Int ||
         k == Kind::Long || k == Kind::I64;
}

class Legacy {
 public:
  Legacy(const std::string& bytes, const std::string& path) : s_(bytes), path_(path) {}

  std::string run() {
    header();
    geometry();
    if (have_points_ && max_index_ >= points_)
      fail(max_index_at_, "a cell refers to point " + std::to_string(max_index_) +
                              " but the file has " + std::to_string(points_) + " points");
    if (!have_points_ && max_index_ >= 0)
      fail(max_index_at_, "cells refer to points but the file has no POINTS");
    check_memory(path_, values_, points_, cells_);
    if (cuts_.empty()) return s_;
    std::string out;
    std::size_t from = 0;
    for (const auto& [b, e] : cuts_) {
      out.append(s_, from, b - from);
      from = e;
    }
    out.append(s_, from, std::string::npos);
    return out;
  }

 private:
  const std::string& s_;
  const std::string& path_;
  std::size_t pos_ = 0;
  bool binary_ = false;
  int major_ = 0;
  bool have_points_ = false;
  long long points_ = 0, cells_ = 0, max_index_ = -1;
  std::size_t max_index_at_ = 0;
  u128 values_ = 0;  // values VTK will hold
  std::vector<std::pair<std::size_t, std::size_t>> cuts_;  // METADATA blocks
  std::map<std::string, std::size_t> cell_sections_;  // where each kind of cell list starts

  std::size_t line_of(std::size_t at) const {
    return 1 + std::size_t(std::count(s_.begin(), s_.begin() + std::min(at, s_.size()), '\n'));
  }
  [[noreturn]] void fail(std::size_t at, const std::string& cause) const {
    throw InputError(path_, "line " + std::to_string(line_of(at)), cause);
  }
  static bool space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r';
  }

  // The next whitespace-separated word ("" at the end), as operator>> reads it; VTK reads
  // words into 256-byte buffers, so a longer one would be split where this does not.
  std::size_t word_at_ = 0;
  std::size_t normals_at_[2] = {std::string::npos, std::string::npos};  // POINT_DATA, CELL_DATA
  std::string word() {
    while (pos_ < s_.size() && space(s_[pos_])) ++pos_;
    word_at_ = pos_;
    while (pos_ < s_.size() && !space(s_[pos_])) ++pos_;
    if (pos_ - word_at_ > 255) fail(word_at_, "a word of more than 255 characters");
    return s_.substr(word_at_, pos_ - word_at_);
  }
  std::string need_word(const std::string& what) {
    std::string w = word();
    if (w.empty()) fail(word_at_, "the file ends where " + what + " should be");
    return w;
  }

  // A whole integer word in [lo, hi] (operator>> fails on anything else).
  long long integer(const std::string& what, long long lo, long long hi) {
    const std::string w = need_word(what);
    const char* b = w.data();
    if (*b == '+') ++b;
    long long v = 0;
    const auto r = std::from_chars(b, w.data() + w.size(), v);
    if (r.ec != std::errc() || r.ptr != w.data() + w.size() || v < lo || v > hi)
      fail(word_at_, "expected " + what + ", found '" + w + "'");
    return v;
  }
  // A count: an integer from 0 to the file's size (no count can be backed by more).
  long long count(const std::string& what) {
    const long long v = integer(what, 0, std::numeric_limits<long long>::max());
    if (v > static_cast<long long>(s_.size()))
      fail(word_at_, what + " " + std::to_string(v) + " is more than a file of " +
                         std::to_string(s_.size()) + " bytes can hold");
    return v;
  }

  // One ASCII value of kind `k`; returns it for integer kinds.
  long long ascii_value(Kind k, const std::string& what) {
    const std::string w = need_word(what);
    auto bad = [&] { fail(word_at_, "expected " + what + ", found '" + w + "'"); };
    if (k == Kind::Float || k == Kind::Double) {
      // operator>> takes [+-] digits [. digits] [e [+-] digits], nothing else (no nan, inf, hex).
      std::size_t i = 0, digits = 0;
      if (i < w.size() && (w[i] == '+' || w[i] == '-')) ++i;
      while (i < w.size() && std::isdigit(static_cast<unsigned char>(w[i]))) ++i, ++digits;
      if (i < w.size() && w[i] == '.') {
        ++i;
        while (i < w.size() && std::isdigit(static_cast<unsigned char>(w[i]))) ++i, ++digits;
      }
      if (digits == 0) bad();
      if (i < w.size() && (w[i] == 'e' || w[i] == 'E')) {
        ++i;
        if (i < w.size() && (w[i] == '+' || w[i] == '-')) ++i;
        std::size_t e = 0;
        while (i < w.size() && std::isdigit(static_cast<unsigned char>(w[i]))) ++i, ++e;
        if (e == 0) bad();
      }
      if (i != w.size()) bad();
      const char* b = w.data() + (w[0] == '+' ? 1 : 0);
      double d = 0;
      const auto r = std::from_chars(b, w.data() + w.size(), d);
      const bool overflow = r.ec == std::errc::result_out_of_range && !(std::fabs(d) < 1);
      if ((r.ec != std::errc() && !overflow && r.ec != std::errc::result_out_of_range) ||
          overflow || !std::isfinite(d) ||
          (k == Kind::Float && std::fabs(d) > double(std::numeric_limits<float>::max())))
        fail(word_at_, what + " '" + w + "' is beyond the range of " +
                           (k == Kind::Float ? "float" : "double"));
      return 0;
    }
    long long lo = std::numeric_limits<long long>::min(), hi = std::numeric_limits<long long>::max();
    switch (k) {
      case Kind::Char: case Kind::UChar: case Kind::IdType: case Kind::Int:
        lo = std::numeric_limits<int>::min(); hi = std::numeric_limits<int>::max(); break;
      case Kind::Short: lo = -32768; hi = 32767; break;
      case Kind::UShort: lo = 0; hi = 65535; break;
      case Kind::UInt: lo = 0; hi = std::numeric_limits<unsigned>::max(); break;
      case Kind::ULong: case Kind::U64: lo = 0; break;  // (values beyond 2^63 are refused)
      default: break;
    }
    const char* b = w.data();
    if (*b == '+') ++b;
    long long v = 0;
    const auto r = std::from_chars(b, w.data() + w.size(), v);
    if (r.ec != std::errc() || r.ptr != w.data() + w.size() || v < lo || v > hi) bad();
    return v;
  }

  // After a type word VTK's binary reads swallow the rest of the line (getline into 256
  // bytes), then read the data: the rest must be blank and end in a newline.
  void end_of_binary_header(const std::string& what) {
    std::size_t i = pos_;
    while (i < s_.size() && (s_[i] == ' ' || s_[i] == '\t' || s_[i] == '\r')) ++i;
    if (i >= s_.size()) fail(pos_, "the file ends before the binary data of " + what);
    if (s_[i] != '\n') fail(i, "binary data of " + what + " must start on the line after its header");
    if (i - pos_ > 250) fail(i, "over 250 blanks before the binary data of " + what);
    pos_ = i + 1;
  }
  std::size_t binary_block(u128 nbytes, const std::string& what) {
    end_of_binary_header(what);
    if (nbytes > s_.size() - pos_)
      fail(pos_, what + " needs " + std::to_string(std::uint64_t(nbytes)) + " bytes of binary data but " +
                     (pos_ == s_.size() ? std::string("the file ends here")
                                        : "only " + std::to_string(s_.size() - pos_) + " are left"));
    const std::size_t at = pos_;
    pos_ += std::size_t(nbytes);
    return at;
  }
  long long binary_integer(std::size_t at, Kind k) const {  // big-endian
    const unsigned n = size_of(k);
    std::uint64_t u = 0;
    for (unsigned i = 0; i < n; ++i) u = u << 8 | static_cast<unsigned char>(s_[at + i]);
    if (is_signed(k) && n < 8 && (u >> (8 * n - 1)) & 1) u |= ~std::uint64_t(0) << (8 * n);
    return static_cast<long long>(u);
  }

  // vtkDataReader::ReadArray: `tuples` x `comps` values of `type`; integer values are returned
  // in `ints` when it is given. Then its check for blank lines and a METADATA block.
  // kDataArrays: what VTK 9.1 downcasts to vtkDataArray (SCALARS, VECTORS, NORMALS, TENSORS,
  // TEXTURE_COORDINATES): a string array there is not a vtkDataArray, so VTK leaks it and stops
  // reading the section without an error, and what follows it (the normals, say) is lost.
  enum Allowed { kAny, kDataArrays, kNumbers, kIntegers };
  void array(const std::string& type, long long tuples, long long comps, const std::string& what,
             Allowed allowed, std::vector<long long>* ints = nullptr) {
    const Kind k = kind_of(type);
    if (k == Kind::Unknown) fail(word_at_, what + ": unknown data type '" + type + "'");
    if (k == Kind::Variant) fail(word_at_, what + ": variant arrays are not read by meshlit");
    if ((allowed != kAny && k == Kind::String) ||
        (allowed >= kNumbers && k == Kind::Bit) ||
        (allowed == kIntegers && !is_integer(k)))
      fail(word_at_, what + ": data type '" + type + "' is not " +
                         (allowed == kIntegers ? "an integer type" : "a numeric type"));
    if (comps < 1) fail(word_at_, what + ": " + std::to_string(comps) + " components");
    const u128 n = u128(tuples) * u128(comps);
    if (n > u128(s_.size()) * 8) fail(word_at_, what + ": more values than the file has bytes");
    values_ += n;
    if (ints) ints->clear();
    if (n == 0) {  // VTK reads nothing at all, not even the end of the line
      after_array(comps);
      return;
    }
    if (k == Kind::String) {
      strings(std::size_t(n), what);
    } else if (binary_) {
      const u128 bytes = k == Kind::Bit ? (n + 7) / 8 : n * size_of(k);
      const std::size_t at = binary_block(bytes, what);
      if (ints) {
        ints->resize(std::size_t(n));
        for (std::size_t i = 0; i < std::size_t(n); ++i)
          (*ints)[i] = binary_integer(at + i * size_of(k), k);
      }
    } else {
      if (ints) {
        ascii_fits(n, what + ": " + std::to_string(std::uint64_t(n)) + " values are more than the ");
        ints->resize(std::size_t(n));
      }
      const Kind read_as = k == Kind::Bit ? Kind::Long : k;
      for (std::size_t i = 0; i < std::size_t(n); ++i) {
        const long long v = ascii_value(read_as, what + " value " + std::to_string(i));
        if (ints) (*ints)[i] = v;
      }
    }
    after_array(comps);
  }

  // The values read are kept in a vector of the declared count, which the count alone must not
  // size (memory 9 times the file, std::bad_alloc for 1 GB): `n` ASCII values after pos_ need
  // a separator and a digit each, the last one's separator being the end of the file at worst.
  void ascii_fits(u128 n, const std::string& cause_start) const {
    const std::size_t left = s_.size() - pos_;
    if (2 * n > u128(left) + 1)
      fail(pos_, cause_start + std::to_string(left) + " bytes left can hold");
  }

  void strings(std::size_t n, const std::string& what) {
    if (binary_) {
      end_of_binary_header(what);
      for (std::size_t i = 0; i < n; ++i) {
        if (pos_ >= s_.size()) fail(pos_, what + ": the file ends in string " + std::to_string(i));
        const unsigned head = static_cast<unsigned char>(s_[pos_]) >> 6;
        const unsigned width = head == 3 ? 1 : head == 2 ? 2 : head == 1 ? 4 : 8;
        if (s_.size() - pos_ < width) fail(pos_, what + ": the file ends in string " + std::to_string(i));
        std::uint64_t len = 0;
        for (unsigned j = 0; j < width; ++j) len = len << 8 | static_cast<unsigned char>(s_[pos_ + j]);
        if (width < 8) len &= (std::uint64_t(1) << (8 * width - 2)) - 1;
        pos_ += width;
        if (len > s_.size() - pos_)
          fail(pos_, what + ": string " + std::to_string(i) + " of " + std::to_string(len) +
                         " bytes runs past the end of the file");
        pos_ += std::size_t(len);
      }
    } else {
      // The rest of the header line, then one line a string.
      for (std::size_t i = 0; i <= n; ++i) {
        const std::size_t nl = s_.find('\n', pos_);
        if (nl == std::string::npos)
          fail(pos_, what + ": the file ends after " + std::to_string(i == 0 ? 0 : i - 1) +
                         " of its " + std::to_string(n) + " strings");
        pos_ = nl + 1;
      }
    }
  }

  // The METADATA block that starts at `p` (its METADATA line), as vtkDataWriter writes it:
  //   COMPONENT_NAMES, then one line a component (`comps`);
  //   INFORMATION n, then n keys, each a line "NAME name LOCATION location" and a line
  //   "DATA ..." (a string vector key's strings on the lines after it, up to the next NAME);
  //   an empty line (or the end of the file) ends it.
  // Returns where the block ends. What VTK reads of a block depends on its key registry (an
  // unknown key is one line, a known one two or more), so the block is cut out of what VTK
  // reads and checked here instead; a count is never used to size anything (INFORMATION
  // 1000000000 is refused when the block runs out of keys).
  std::size_t metadata_block(std::size_t p, long long comps) {
    std::size_t line_at = p;
    auto next_line = [&](std::string& line) {
      if (p >= s_.size()) return false;
      line_at = p;
      std::size_t nl = s_.find('\n', p);
      if (nl == std::string::npos) nl = s_.size();
      line = s_.substr(p, nl - p);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      p = std::min(nl + 1, s_.size());
      return true;
    };
    auto peek = [&](std::string& line) {
      const std::size_t keep_p = p, keep_at = line_at;
      const bool got = next_line(line);
      p = keep_p;
      line_at = keep_at;
      return got;
    };
    std::string line;
    const std::size_t block_at = p;
    next_line(line);  // METADATA
    if (lower(line).find_first_not_of(' ', 8) != std::string::npos)
      fail(line_at, "a METADATA line with more on it: '" + line + "'");
    bool names_done = false, info_done = false;
    while (next_line(line) && !line.empty()) {
      const std::string l = lower(line);
      const std::size_t at = line_at;
      if (starts(l, "component_names")) {
        if (names_done) fail(at, "a second COMPONENT_NAMES in one METADATA block");
        names_done = true;
        // One line a component, empty where it has no name (vtkDataWriter writes those too).
        for (long long c = 0; c < comps; ++c)
          if (!next_line(line))
            fail(line_at, "METADATA COMPONENT_NAMES: the file ends after " + std::to_string(c) +
                              " of the array's " + std::to_string(comps) + " component names");
      } else if (starts(l, "information")) {
        if (info_done) fail(at, "a second INFORMATION in one METADATA block");
        info_done = true;
        const std::string n_text = line.substr(11);
        const std::size_t b = n_text.find_first_not_of(' ');
        long long n = -1;
        if (b != std::string::npos) {
          const auto r = std::from_chars(n_text.data() + b, n_text.data() + n_text.size(), n);
          if (r.ec != std::errc() || n_text.find_first_not_of(' ', std::size_t(r.ptr - n_text.data())) != std::string::npos)
            n = -1;
        }
        if (n < 0) fail(at, "expected INFORMATION and a key count, found '" + line + "'");
        const std::string info = "INFORMATION " + std::to_string(n) + " (line " +
                                 std::to_string(line_of(at)) + ")";
        for (long long k = 0; k < n; ++k) {
          do {  // VTK skips empty lines before a key
            if (!next_line(line))
              fail(line_at, info + ": the file ends after " + std::to_string(k) + " of its keys");
          } while (line.empty());
          // "NAME name LOCATION location": four words.
          std::size_t w = 0, i = 0;
          std::string words[5];
          while (i < line.size() && w < 5) {
            while (i < line.size() && line[i] == ' ') ++i;
            const std::size_t s0 = i;
            while (i < line.size() && line[i] != ' ') ++i;
            if (i > s0) words[w++] = line.substr(s0, i - s0);
          }
          if (w != 4 || words[0] != "NAME" || words[2] != "LOCATION")
            fail(line_at, info + ": key " + std::to_string(k) +
                              " should be 'NAME name LOCATION location', found '" + line + "'");
          if (!next_line(line) || line.compare(0, 4, "DATA") != 0)
            fail(line_at, info + ": key " + words[1] + " has no DATA line after its NAME line");
          // A string vector key's strings: the lines up to the next key or the block's end.
          // vtkDataWriter writes a space in a string as %20, so a line with a space is not one
          // (a block not ended by an empty line: VTK reads on to the next one, and the section
          // that follows, POLYGONS or NORMALS, was lost without a word).
          while (peek(line) && !line.empty() && line.compare(0, 5, "NAME ") != 0) {
            next_line(line);
            if (line.find(' ') != std::string::npos)
              fail(line_at, "METADATA (line " + std::to_string(line_of(block_at)) + "): '" +
                                line.substr(0, 40) +
                                "' where an empty line should end the block (VTK would read "
                                "it, and the lines up to the next empty one, as part of it)");
          }
        }
      } else {
        fail(at, "METADATA: expected COMPONENT_NAMES, INFORMATION or an empty line, found '" +
                     line + "'");
      }
    }
    return p;
  }

  // ReadArray's end: blank lines are popped (a run of 256 spaces or carriage returns with no
  // newline makes VTK 9.1 loop forever), then a line starting with "metadata" opens a METADATA
  // block, which is cut out of what VTK reads (see vtk_check.hpp).
  void after_array(long long comps) {
    std::size_t p = pos_;
    for (;;) {
      std::size_t i = p;
      while (i < s_.size() && i - p < 256 && (s_[i] == ' ' || s_[i] == '\r')) ++i;
      if (i - p == 256) fail(p, "256 blanks in a row after an array (VTK 9.1 hangs on them)");
      if (i < s_.size() && s_[i] == '\n') {
        p = i + 1;
        continue;
      }
      break;
    }
    if (s_.size() - p < 8 || lower(s_.substr(p, 8)) != "metadata") return;
    const std::size_t begin = p;
    p = metadata_block(p, comps);
    cuts_.emplace_back(begin, p);
    pos_ = p;
    // VTK looks for one METADATA block after an array, not two.
    std::size_t q = p;
    while (q < s_.size() && space(s_[q])) ++q;
    if (s_.size() - q >= 8 && lower(s_.substr(q, 8)) == "metadata")
      fail(q, "two METADATA blocks after one array");
  }

  void header() {
    static const char kMagic[] = "# vtk DataFile Version";
    if (s_.compare(0, sizeof kMagic - 1, kMagic) != 0)
      throw InputError(path_, "header", "not a legacy VTK file: it does not start with '" +
                                            std::string(kMagic) + "'");
    const std::size_t nl1 = s_.find('\n');
    if (nl1 == std::string::npos) fail(0, "the file ends in its first line");
    // sscanf("%d.%d") after the prefix: a major version of 5 or more means OFFSETS/CONNECTIVITY.
    {
      std::size_t i = sizeof kMagic - 1;
      while (i < nl1 && std::isspace(static_cast<unsigned char>(s_[i]))) ++i;
      int v = 0;
      const auto r = std::from_chars(s_.data() + i, s_.data() + nl1, v);
      int minor = 0;
      if (r.ec == std::errc() && r.ptr < s_.data() + nl1 && *r.ptr == '.') {
        const char* m = r.ptr + 1;
        while (m < s_.data() + nl1 && std::isspace(static_cast<unsigned char>(*m))) ++m;
        if (std::from_chars(m, s_.data() + nl1, minor).ec == std::errc()) major_ = v;
      }
    }
    const std::size_t nl2 = s_.find('\n', nl1 + 1);
    if (nl2 == std::string::npos) fail(nl1 + 1, "the file ends in its title line");
    pos_ = nl2 + 1;
    const std::string type = lower(need_word("ASCII or BINARY"));
    if (starts(type, "ascii"))
      binary_ = false;
    else if (starts(type, "binary"))
      binary_ = true;
    else
      fail(word_at_, "expected ASCII or BINARY, found '" + type + "'");
    const std::string ds = lower(need_word("DATASET"));
    if (!starts(ds, "dataset")) fail(word_at_, "expected DATASET POLYDATA, found '" + ds + "'");
    const std::string kind = need_word("the dataset type");
    if (!starts(lower(kind), "polydata"))
      throw InputError(path_, "header", "not a legacy VTK POLYDATA file (DATASET " + kind + ")");
  }

  void geometry() {
    for (;;) {
      const std::string w = word();
      if (w.empty()) return;
      const std::string kw = lower(w);
      const std::size_t at = word_at_;
      if (starts(kw, "field")) {
        field();
      } else if (starts(kw, "points")) {
        if (have_points_) fail(at, "a second POINTS section");
        points_ = count("the point count");
        const std::string type = need_word("the points' data type");
        array(type, points_, 3, "POINTS", kNumbers);
        have_points_ = true;
      } else if (starts(kw, "vertices") || starts(kw, "lines") || starts(kw, "polygons") ||
                 starts(kw, "triangle_strips")) {
        // VTK 9.1 reads a second section of one kind in place of the first: the first one's
        // cells would be lost without a word.
        const char* kind = starts(kw, "vertices") ? "VERTICES" : starts(kw, "lines") ? "LINES"
                           : starts(kw, "polygons") ? "POLYGONS" : "TRIANGLE_STRIPS";
        const auto [first, inserted] = cell_sections_.try_emplace(kind, at);
        if (!inserted)
          fail(at, std::string("a second ") + kind + " section (VTK would keep only the last; the first is at line " +
                       std::to_string(line_of(first->second)) + ")");
        cell_list(w);
      } else if (starts(kw, "cell_data") || starts(kw, "point_data")) {
        const bool points = starts(kw, "point_data");
        const long long n = count(points ? "the point data count" : "the cell data count");
        const long long have = points ? points_ : cells_;
        if (n != have)
          fail(word_at_, std::string(points ? "POINT_DATA " : "CELL_DATA ") + std::to_string(n) +
                             " but the file has " + std::to_string(have) +
                             (points ? " points" : " cells"));
        attributes(points);
        return;
      } else {
        fail(at, "unknown keyword '" + w + "'");
      }
    }
  }

  void note_index(long long v, std::size_t at) {
    if (v < 0) fail(at, "a cell refers to point " + std::to_string(v));
    if (v > max_index_) {
      max_index_ = v;
      max_index_at_ = at;
    }
  }

  void cell_list(const std::string& kw) {
    if (major_ >= 5) {
      const long long n_offsets = count(kw + "'s offset count");
      const long long n_conn = count(kw + "'s connectivity size");
      if (n_offsets == 0) return;  // VTK reads nothing more
      if (lower(need_word("OFFSETS")) != "offsets") fail(word_at_, kw + ": expected OFFSETS");
      std::vector<long long> offsets, conn;
      array(need_word("the offsets' data type"), n_offsets, 1, kw + " OFFSETS", kIntegers, &offsets);
      if (lower(need_word("CONNECTIVITY")) != "connectivity")
        fail(word_at_, kw + ": expected CONNECTIVITY after the offsets");
      const std::size_t at = word_at_;
      array(need_word("the connectivity's data type"), n_conn, 1, kw + " CONNECTIVITY", kIntegers, &conn);
      if (offsets.front() != 0) fail(at, kw + ": the first offset is " + std::to_string(offsets.front()) + ", not 0");
      for (std::size_t i = 1; i < offsets.size(); ++i)
        if (offsets[i] < offsets[i - 1])
          fail(at, kw + ": offset " + std::to_string(i) + " is smaller than the one before");
      if (offsets.back() != n_conn)
        fail(at, kw + ": the last offset is " + std::to_string(offsets.back()) +
                     " but the connectivity has " + std::to_string(n_conn) + " values");
      for (long long v : conn) note_index(v, at);
      cells_ += n_offsets - 1;
      return;
    }
    // Before 5.0: "KW cells size", then `size` ints, each cell its point count and its points.
    const long long n_cells = count(kw + "'s cell count");
    const long long size = count(kw + "'s list size");
    const std::size_t at = word_at_;
    std::vector<long long> v;
    if (binary_) {
      const std::size_t data = binary_block(u128(size) * 4, kw);  // read even when size is 0
      v.resize(std::size_t(size));
      for (std::size_t i = 0; i < v.size(); ++i) v[i] = binary_integer(data + 4 * i, Kind::Int);
    } else {
      ascii_fits(u128(size), kw + "'s list size " + std::to_string(size) + " is more values than the ");
      v.resize(std::size_t(size));
      for (std::size_t i = 0; i < v.size(); ++i)
        v[i] = ascii_value(Kind::Int, kw + " value " + std::to_string(i));
    }
    values_ += u128(size);
    std::size_t j = 0;
    for (long long c = 0; c < n_cells; ++c) {
      if (j >= v.size())
        fail(at, kw + " declares " + std::to_string(n_cells) + " cells in " + std::to_string(size) +
                     " values, but they run out after " + std::to_string(c) + " cells");
      const long long k = v[j];
      if (k < 0) fail(at, kw + ": cell " + std::to_string(c) + " has " + std::to_string(k) + " points");
      if (u128(k) > v.size() - j - 1)
        fail(at, kw + ": cell " + std::to_string(c) + " has " + std::to_string(k) +
                     " points, more than the list has left");
      for (long long i = 1; i <= k; ++i) note_index(v[j + std::size_t(i)], at);
      j += std::size_t(k) + 1;
    }
    if (j != v.size())
      fail(at, kw + " declares " + std::to_string(size) + " values but its " +
                   std::to_string(n_cells) + " cells use " + std::to_string(j));
    cells_ += n_cells;
  }

  void field() {
    need_word("the field's name");
    const long long arrays = integer("the field's array count", 0, std::numeric_limits<int>::max());
    for (long long i = 0; i < arrays; ++i) {
      const std::string name = need_word("a field array's name");
      if (name == "NULL_ARRAY") continue;
      const long long comps = count("a field array's component count");
      const long long tuples = count("a field array's tuple count");
      array(need_word("a field array's data type"), tuples, comps, "FIELD array " + name, kAny);
    }
  }

  void attributes(bool point_data) {
    bool other_done = false;
    for (;;) {
      const std::string w = word();
      if (w.empty()) return;
      const std::string kw = lower(w);
      const long long n = point_data ? points_ : cells_;
      const std::string where = std::string(point_data ? "POINT_DATA " : "CELL_DATA ") + w;
      if (starts(kw, "scalars")) {
        need_word("the scalars' name");
        const std::string type = need_word("the scalars' data type");
        const std::size_t type_at = word_at_;
        std::string key = need_word("LOOKUP_TABLE or a component count");
        long long comps = 1;
        if (lower(key) != "lookup_table") {
          const std::size_t at = word_at_;
          const char* b = key.data();
          if (std::from_chars(b, b + key.size(), comps).ptr != b + key.size() || comps < 1 ||
              comps > static_cast<long long>(s_.size()))
            fail(at, where + ": expected a component count, found '" + key + "'");
          key = need_word("LOOKUP_TABLE");
        }
        if (lower(key) != "lookup_table") fail(word_at_, where + ": expected LOOKUP_TABLE, found '" + key + "'");
        need_word("the lookup table's name");
        word_at_ = type_at;  // a bad type is reported on its own line
        array(type, n, comps, where, kDataArrays);
      } else if (starts(kw, "vectors") || starts(kw, "normals") || starts(kw, "tensors")) {
        const long long comps = starts(kw, "tensors6") ? 6 : starts(kw, "tensors") ? 9 : 3;
        if (starts(kw, "normals")) {
          // Only the first NORMALS becomes the normals: a second one was dropped silently.
          std::size_t& first = normals_at_[point_data ? 0 : 1];
          if (first != std::string::npos)
            fail(word_at_, "a second NORMALS in " + std::string(point_data ? "POINT_DATA" : "CELL_DATA") +
                               " (VTK would keep only the first, at line " + std::to_string(line_of(first)) + ")");
          first = word_at_;
        }
        need_word("the array's name");
        array(need_word("the data type"), n, comps, where, kDataArrays);
      } else if (starts(kw, "texture_coordinates")) {
        need_word("the array's name");
        const long long dim = integer("a dimension of 1, 2 or 3", 1, 3);
        array(need_word("the data type"), n, dim, where, kDataArrays);
      } else if (starts(kw, "global_ids")) {
        need_word("the array's name");
        array(need_word("the data type"), n, 1, where, kNumbers);
      } else if (starts(kw, "pedigree_ids") || (point_data && starts(kw, "edge_flags"))) {
        need_word("the array's name");
        array(need_word("the data type"), n, 1, where, kAny);
      } else if (starts(kw, "color_scalars")) {
        need_word("the array's name");
        const long long comps = integer("a component count", 1, std::numeric_limits<int>::max());
        array(binary_ ? "unsigned_char" : "float", n, comps, where, kAny);
      } else if (starts(kw, "lookup_table")) {
        need_word("the lookup table's name");
        const long long size = integer("the lookup table's size", 0, std::numeric_limits<int>::max());
        if (u128(size) * 4 > s_.size()) fail(word_at_, where + ": more entries than the file has bytes");
        values_ += u128(size) * 4;
        if (binary_) {
          binary_block(u128(size) * 4, where);
        } else {
          for (long long i = 0; i < 4 * size; ++i)
            ascii_value(Kind::Float, where + " value " + std::to_string(i));
        }
      } else if (starts(kw, "field")) {
        field();
      } else if (starts(kw, point_data ? "cell_data" : "point_data")) {
        // VTK recurses here: once is all meshlit allows.
        if (other_done) fail(word_at_, "a second " + w + " section");
        other_done = true;
        const long long m = count("the count");
        const long long want = point_data ? cells_ : points_;
        if (m != want)
          fail(word_at_, w + " " + std::to_string(m) + " but the file has " + std::to_string(want) +
                             (point_data ? " cells" : " points"));
        point_data = !point_data;
      } else {
        fail(word_at_, "unknown " + std::string(point_data ? "point" : "cell") + " attribute '" + w + "'");
      }
    }
  }
};
}  // namespace

std::string check_legacy_vtk(const std::string& bytes, const std::string& path) {
  return Legacy(bytes, path).run();
}

}  // namespace meshlit::detail
