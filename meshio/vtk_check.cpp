// The structural checks of VTK files before VTK 9.1 reads them (vtk_check.hpp). No VTK here:
// the rules below restate what vtkDataReader / vtkPolyDataReader (legacy) and the XML readers
// do with the bytes, so that only a file whose every count is backed by its bytes gets there.

#include "meshio/vtk_check.hpp"

#include <zlib.h>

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

namespace meshlit::detail {
namespace {

using u128 = unsigned __int128;

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
bool starts(const std::string& s, const char* prefix) {
  return s.compare(0, std::strlen(prefix), prefix) == 0;
}

// Memory: VTK's arrays (at most 8 bytes a value, held twice while they are converted), the
// mesh meshlit builds (about 120 bytes a vertex and 400 a face, builder.cpp) and, for XML, the
// element tree VTK's parser keeps: 2.4 to 2.8 KB an element measured (vtkXMLDataElement),
// even for "<a/>", so that 100000 one-array pieces (10 MB) take 800 MB in VTK.
void check_memory(const std::string& path, u128 values, u128 points, u128 faces,
                  u128 xml_elements = 0) {
  const u128 need = 16 * values + 120 * points + 400 * faces + 4096 * xml_elements;
  const std::size_t have = available_memory();
  if (have > 0 && need > u128(0.8 * double(have)))
    throw InputError(path, "",
                     "reading its " + std::to_string(std::uint64_t(points)) + " points" +
                         (xml_elements ? ", " : " and ") + std::to_string(std::uint64_t(faces)) +
                         " cells" +
                         (xml_elements ? " and " + std::to_string(std::uint64_t(xml_elements)) +
                                             " XML elements"
                                       : std::string()) +
                         " needs about " +
                         std::to_string(std::uint64_t(need >> 20)) + " MiB; " +
                         std::to_string(have >> 20) + " MiB are available");
}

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
  enum Allowed { kAny, kNumbers, kIntegers };
  void array(const std::string& type, long long tuples, long long comps, const std::string& what,
             Allowed allowed, std::vector<long long>* ints = nullptr) {
    const Kind k = kind_of(type);
    if (k == Kind::Unknown) fail(word_at_, what + ": unknown data type '" + type + "'");
    if (k == Kind::Variant) fail(word_at_, what + ": variant arrays are not read by meshlit");
    if ((allowed != kAny && (k == Kind::String || k == Kind::Bit)) ||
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
        for (long long c = 0; c < comps; ++c)
          if (!next_line(line) || line.empty())
            fail(line_at, "METADATA COMPONENT_NAMES: the block ends after " + std::to_string(c) +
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
          while (peek(line) && !line.empty() && line.compare(0, 5, "NAME ") != 0) next_line(line);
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
      } else if (starts(kw, "cell_data")) {
        const long long n = count("the cell data count");
        if (n != cells_) fail(word_at_, "CELL_DATA " + std::to_string(n) + " but the file has " +
                                            std::to_string(cells_) + " cells");
        attributes(false);
        return;
      } else if (starts(kw, "point_data")) {
        const long long n = count("the point data count");
        if (n != points_) fail(word_at_, "POINT_DATA " + std::to_string(n) + " but the file has " +
                                             std::to_string(points_) + " points");
        attributes(true);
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
        array(type, n, comps, where, kAny);
      } else if (starts(kw, "vectors") || starts(kw, "normals") || starts(kw, "tensors")) {
        const long long comps = starts(kw, "tensors6") ? 6 : starts(kw, "tensors") ? 9 : 3;
        need_word("the array's name");
        array(need_word("the data type"), n, comps, where, kAny);
      } else if (starts(kw, "texture_coordinates")) {
        need_word("the array's name");
        const long long dim = integer("a dimension of 1, 2 or 3", 1, 3);
        array(need_word("the data type"), n, dim, where, kAny);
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


// ------------------------------------------------------------------ XML .vtp

struct XmlArray {
  std::map<std::string, std::string> attr;
  std::string section;  // the parent element: Points, PointData, CellData, Polys, FieldData, ...
  std::size_t piece = std::string::npos;  // the Piece it is in (pieces_), npos outside any
  std::size_t at = 0;
  std::string text;     // inline character data (child elements left out)
};

// Elements nested deeper than this are refused: VTK 9.1's XML reader handles the element tree
// recursively (150000 nested elements overflowed its stack, 100000 took 282 MB), and a .vtp as
// VTK writes it nests 7 deep (VTKFile, PolyData, Piece, PointData, DataArray, InformationKey,
// Value).
constexpr std::size_t kMaxXmlDepth = 64;

class Vtp {
 public:
  Vtp(const std::string& bytes, const std::string& path) : s_(bytes), path_(path) {}

  void run() {
    scan();
    if (!root_seen_) return;  // not a VTKFile: VTK's own error says so
    if (appended_base64_ && appended_ != std::string::npos) index_stops();
    const std::string order = root_.count("byte_order") ? root_["byte_order"] : "LittleEndian";
    big_endian_ = order == "BigEndian";
    const std::string ht = root_.count("header_type") ? root_["header_type"] : "UInt32";
    if (ht != "UInt32" && ht != "UInt64") fail(0, "header_type '" + ht + "' is not UInt32 or UInt64");
    header_size_ = ht == "UInt64" ? 8 : 4;
    if (root_.count("compressor")) {
      compressor_ = root_["compressor"];
      if (compressor_ != "vtkZLibDataCompressor")
        fail(0, "data compressed by " + compressor_ + ": meshlit checks zlib-compressed .vtp data only");
    }
    u128 points = 0, faces = 0, values = 0;
    for (std::size_t p = 0; p < pieces_.size(); ++p) {
      Piece& pc = pieces_[p];
      points += pc.points;
      faces += pc.cells[3] + pc.cells[2];
      // The piece's arrays: scan() appends them in file order, so each piece's are the run
      // from its first to the next piece's first. (Looking through all of arrays_ for every
      // piece made pieces x arrays: 100000 one-array pieces took 38 s.)
      const std::size_t first = pc.first_array,
                        last = p + 1 < pieces_.size() ? pieces_[p + 1].first_array : arrays_.size();
      auto find = [&](const std::string& section, const char* name) -> const XmlArray* {
        for (std::size_t i = first; i < last; ++i)
          if (arrays_[i].piece == p && arrays_[i].section == section &&
              (!name || attr(arrays_[i], "Name") == name))
            return &arrays_[i];
        return nullptr;
      };
      if (pc.points > 0) {
        const XmlArray* a = find("Points", nullptr);
        if (!a) fail(pc.at, "the piece has " + std::to_string(pc.points) + " points but no Points array");
        if (attr(*a, "NumberOfComponents") != "3")
          fail(a->at, "the Points array must have NumberOfComponents=\"3\"");
        values += need(*a, pc.points, "Points");
      }
      static const char* kCells[4] = {"Verts", "Lines", "Strips", "Polys"};
      for (int c = 0; c < 4; ++c) {
        if (pc.cells[c] == 0) continue;
        const XmlArray* off = find(kCells[c], "offsets");
        const XmlArray* conn = find(kCells[c], "connectivity");
        if (!off || !conn)
          fail(pc.at, std::string("the piece has ") + std::to_string(pc.cells[c]) + " " + kCells[c] +
                          " cells but no offsets and connectivity arrays for them");
        values += need(*off, pc.cells[c], std::string(kCells[c]) + " offsets");
        const std::vector<long long> o = integers(*off, pc.cells[c]);
        long long prev = 0;
        for (std::size_t i = 0; i < o.size(); ++i) {
          if (o[i] < prev)
            fail(off->at, std::string(kCells[c]) + " offset " + std::to_string(i) + " is " +
                              std::to_string(o[i]) + ", below the one before");
          prev = o[i];
        }
        values += need(*conn, std::uint64_t(prev), std::string(kCells[c]) + " connectivity");
      }
      for (std::size_t i = first; i < last; ++i) {
        const XmlArray& a = arrays_[i];
        if (a.piece != p) continue;
        if (a.section == "PointData") values += need(a, pc.points, "PointData " + attr(a, "Name"));
        if (a.section == "CellData")
          values += need(a, pc.cells[0] + pc.cells[1] + pc.cells[2] + pc.cells[3],
                         "CellData " + attr(a, "Name"));
      }
    }
    // Every other array (FieldData's, or one in a section VTK does not size by the piece):
    // VTK sizes a FieldData array by its NumberOfTuples, which must be backed like the rest.
    for (const XmlArray& a : arrays_) {
      if (a.piece != std::string::npos && sized_by_piece(a.section)) continue;
      const auto it = a.attr.find("NumberOfTuples");
      if (it == a.attr.end()) continue;  // VTK reads none of its values
      const std::string what = attr(a, "Name").empty() ? a.section : a.section + " " + attr(a, "Name");
      const std::uint64_t tuples = number(it->second, a.at, what + " NumberOfTuples");
      if (tuples > std::uint64_t(std::numeric_limits<int>::max()))
        fail(a.at, what + ": NumberOfTuples " + it->second + " is beyond what VTK reads (an int)");
      values += need(a, tuples, what);
    }
    check_memory(path_, values, points, faces, elements_);
  }

 private:
  struct Piece {
    std::uint64_t points = 0, cells[4] = {0, 0, 0, 0};
    std::size_t at = 0;
    std::size_t first_array = 0;  // its arrays are arrays_[first_array] to the next piece's
  };
  static bool sized_by_piece(const std::string& section) {
    return section == "Points" || section == "Verts" || section == "Lines" || section == "Strips" ||
           section == "Polys" || section == "PointData" || section == "CellData";
  }
  const std::string& s_;
  const std::string& path_;
  std::map<std::string, std::string> root_;
  bool root_seen_ = false, big_endian_ = false;
  unsigned header_size_ = 4;
  std::string compressor_;
  std::vector<Piece> pieces_;
  std::vector<XmlArray> arrays_;
  std::uint64_t elements_ = 0;  // every element before the appended data, as VTK's parser keeps them
  std::size_t appended_ = std::string::npos, appended_end_ = 0;
  bool appended_base64_ = false;

  std::size_t line_of(std::size_t at) const {
    return 1 + std::size_t(std::count(s_.begin(), s_.begin() + std::min(at, s_.size()), '\n'));
  }
  [[noreturn]] void fail(std::size_t at, const std::string& cause) const {
    throw InputError(path_, "line " + std::to_string(line_of(at)), cause);
  }
  static std::string attr(const XmlArray& a, const char* name) {
    const auto it = a.attr.find(name);
    return it == a.attr.end() ? std::string() : it->second;
  }
  std::uint64_t number(const std::string& text, std::size_t at, const std::string& what) const {
    std::uint64_t v = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size())
      fail(at, what + " '" + text + "' is not a whole number");
    return v;
  }

  // Elements, attributes and the character data of DataArrays; the appended block is found,
  // not parsed. Enough of XML for VTK's files; what this does not understand VTK refuses.
  // One pass, no recursion: the open elements are a stack of names, at most kMaxXmlDepth deep.
  void scan() {
    std::vector<std::string> open;
    std::size_t text_depth = 0;   // open.size() while in the last array's element, else 0
    std::size_t piece_depth = 0;  // open.size() while in the last Piece, else 0
    std::size_t p = 0;
    while (p < s_.size()) {
      const std::size_t lt = s_.find('<', p);
      if (lt == std::string::npos) break;
      if (text_depth != 0 && open.size() == text_depth) arrays_.back().text.append(s_, p, lt - p);
      if (s_.compare(lt, 4, "<!--") == 0) {
        const std::size_t e = s_.find("-->", lt + 4);
        if (e == std::string::npos) fail(lt, "a comment that never ends");
        p = e + 3;
        continue;
      }
      if (s_.compare(lt, 2, "<?") == 0 || s_.compare(lt, 2, "<!") == 0) {
        const std::size_t e = s_.find('>', lt);
        if (e == std::string::npos) fail(lt, "a declaration that never ends");
        p = e + 1;
        continue;
      }
      const std::size_t gt = s_.find('>', lt);
      if (gt == std::string::npos) fail(lt, "a tag that never ends");
      if (s_[lt + 1] == '/') {
        if (open.size() == text_depth) text_depth = 0;
        if (open.size() == piece_depth) piece_depth = 0;
        if (!open.empty()) open.pop_back();
        p = gt + 1;
        continue;
      }
      std::size_t i = lt + 1;
      while (i < gt && !std::isspace(static_cast<unsigned char>(s_[i])) && s_[i] != '/') ++i;
      const std::string name = s_.substr(lt + 1, i - lt - 1);
      std::map<std::string, std::string> attrs;
      while (i < gt) {
        while (i < gt && (std::isspace(static_cast<unsigned char>(s_[i])) || s_[i] == '/')) ++i;
        // The '=' is looked for in this tag only: looked for in the rest of the file, every
        // tag without one ("<a/>", "</Piece>" is not one) cost the rest of the file.
        if (i >= gt) break;
        const std::size_t eq = std::size_t(std::find(s_.begin() + i, s_.begin() + gt, '=') - s_.begin());
        if (eq == gt) break;
        std::string key = s_.substr(i, eq - i);
        while (!key.empty() && std::isspace(static_cast<unsigned char>(key.back()))) key.pop_back();
        std::size_t q = eq + 1;
        while (q < gt && std::isspace(static_cast<unsigned char>(s_[q]))) ++q;
        if (q >= gt || (s_[q] != '"' && s_[q] != '\'')) fail(lt, "attribute " + key + " has no quoted value");
        const std::size_t end = s_.find(s_[q], q + 1);
        if (end == std::string::npos || end > gt) fail(lt, "attribute " + key + " never ends");
        attrs[key] = s_.substr(q + 1, end - q - 1);
        i = end + 1;
      }
      const bool empty = s_[gt - 1] == '/';
      ++elements_;
      if (open.size() >= kMaxXmlDepth)
        fail(lt, "XML elements nested more than " + std::to_string(kMaxXmlDepth) +
                     " deep (at byte " + std::to_string(lt) + ", in " + printable_name(open.back()) +
                     ")");
      const std::string parent = open.empty() ? std::string() : open.back();
      bool is_array = false;
      if (name == "VTKFile" && !root_seen_) {
        root_ = attrs;
        root_seen_ = true;
      } else if (name == "Piece") {
        Piece pc;
        pc.at = lt;
        pc.first_array = arrays_.size();
        static const char* kCounts[5] = {"NumberOfPoints", "NumberOfVerts", "NumberOfLines",
                                         "NumberOfStrips", "NumberOfPolys"};
        for (int k = 0; k < 5; ++k) {
          const auto it = attrs.find(kCounts[k]);
          const std::uint64_t v = it == attrs.end() ? 0 : number(it->second, lt, kCounts[k]);
          if (v > std::uint64_t(std::numeric_limits<long long>::max() / 64))
            fail(lt, std::string(kCounts[k]) + " " + it->second + " is beyond any file");
          (k == 0 ? pc.points : pc.cells[k - 1]) = v;
        }
        pieces_.push_back(pc);
        if (!empty) piece_depth = open.size() + 1;
      } else if (name == "DataArray" || name == "Array" || parent == "FieldData") {
        // Every array, wherever it is (VTK's FieldData takes any element as one).
        XmlArray a;
        a.attr = attrs;
        a.section = parent;
        a.piece = piece_depth != 0 ? pieces_.size() - 1 : std::string::npos;
        a.at = lt;
        arrays_.push_back(a);
        is_array = true;
      } else if (name == "AppendedData") {
        const auto it = attrs.find("encoding");
        appended_base64_ = it != attrs.end() && it->second == "base64";
        const std::size_t u = s_.find('_', gt + 1);
        if (u == std::string::npos) fail(lt, "AppendedData without its '_' mark");
        appended_ = u + 1;
        const std::size_t close = s_.rfind("</AppendedData>");
        appended_end_ = close == std::string::npos || close < appended_ ? s_.size() : close;
        return;
      }
      if (!empty) {
        open.push_back(name);
        if (is_array) text_depth = open.size();
      }
      p = gt + 1;
    }
  }
  static std::string printable_name(const std::string& name) {
    return name.size() <= 32 ? "<" + name + ">" : "<" + name.substr(0, 32) + "...>";
  }

  static int b64(char c) {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  }
  // Decodes the base64 text `t` from `pos` as one stream of `max_bytes` bytes at most (quads
  // are decoded until the stream's padding, a character that is not base64, or `max_bytes`).
  // Whitespace is skipped in an array's inline text (`skip_space`), not in appended data:
  // VTK's stream (vtkBase64InputStream) reads appended data four characters at a time and
  // takes a space there for the end of the data, as base64_bytes_from does.
  static std::string decode(const std::string& t, std::size_t& pos, u128 max_bytes,
                            bool skip_space) {
    std::string out;
    int quad[4], n = 0;
    while (pos < t.size() && u128(out.size()) < max_bytes) {
      const char c = t[pos++];
      if (skip_space && std::isspace(static_cast<unsigned char>(c))) continue;
      quad[n++] = c == '=' ? -2 : b64(c);
      if (n < 4) continue;
      n = 0;
      if (quad[0] < 0 || quad[1] < 0) break;
      out += char(quad[0] << 2 | quad[1] >> 4);
      if (quad[2] == -2) break;
      if (quad[2] < 0) break;
      out += char((quad[1] & 15) << 4 | quad[2] >> 2);
      if (quad[3] == -2) break;
      if (quad[3] < 0) break;
      out += char((quad[2] & 3) << 6 | quad[3]);
    }
    return out;
  }

  // Appended base64 data is one text which every array's offset points into, and any number of
  // arrays may point at the same bytes. What decode() gets from a position there is fixed by the
  // first character from it on that is not a base64 digit (padding, the '<' of
  // </AppendedData>, a space, anything else), so a block's length is checked against that
  // instead of by decoding the block: stops_[k] is the first such character at or after
  // appended_ + 64 k, made in one pass, and finding it from any position takes at most 64
  // steps. (Decoding each array's block whole cost K x L for K arrays over L bytes: 34 s for
  // 1500 arrays over 4 MB.)
  std::vector<std::size_t> stops_;
  static bool stop(char c) { return b64(c) < 0; }
  void index_stops() {
    stops_.assign((s_.size() - appended_) / 64 + 1, s_.size());
    std::size_t next = s_.size();
    for (std::size_t i = s_.size(); i-- > appended_;) {
      if (stop(s_[i])) next = i;
      if ((i - appended_) % 64 == 0) stops_[(i - appended_) / 64] = next;
    }
  }
  std::size_t stop_from(std::size_t p) const {
    const std::size_t k = (p - appended_ + 63) / 64;  // the first entry at or after p
    const std::size_t boundary = std::min(appended_ + 64 * k, s_.size());
    for (std::size_t i = p; i < boundary; ++i)
      if (stop(s_[i])) return i;
    return k < stops_.size() ? stops_[k] : s_.size();
  }
  // The bytes decode(s_, p, any, false) gives: 3 for each whole quad before the stop, and 1 or
  // 2 more when the stop is the third or fourth character of a quad the file completes.
  u128 base64_bytes_from(std::size_t p) const {
    const std::size_t t = stop_from(p), j = (t - p) % 4;
    u128 bytes = u128(t - p) / 4 * 3;
    if (j >= 2 && t < s_.size() && s_.size() - t > 3 - j) bytes += j - 1;
    return bytes;
  }

  std::uint64_t word(const std::string& b, std::size_t at, unsigned n) const {
    std::uint64_t v = 0;
    for (unsigned i = 0; i < n; ++i) {
      const unsigned byte = static_cast<unsigned char>(b[at + i]);
      v |= std::uint64_t(byte) << (8 * (big_endian_ ? n - 1 - i : i));
    }
    return v;
  }

  static unsigned word_size(const std::string& type) {
    if (type == "Int8" || type == "UInt8") return 1;
    if (type == "Int16" || type == "UInt16") return 2;
    if (type == "Int32" || type == "UInt32" || type == "Float32") return 4;
    if (type == "Int64" || type == "UInt64" || type == "Float64") return 8;
    return 0;
  }

  // The array's length in bytes (words in ASCII), and the first `want` bytes (words) of its
  // data, decompressed (only for what is decoded: offsets); the header's sizes must be backed
  // by the bytes present. Only what is wanted is copied or decoded: arrays may share one block
  // of appended data (see stops_), and each copying or decoding it whole made K x L.
  struct Block {
    u128 length = 0;     // bytes of data, uncompressed
    std::string data;    // the first `want` bytes
    bool ascii = false;
    std::vector<std::string> words;  // ascii: the first `want` words
  };
  Block block(const XmlArray& a, u128 want) const {
    Block out;
    const std::string format = attr(a, "format");
    const std::string what = attr(a, "Name").empty() ? a.section : a.section + " " + attr(a, "Name");
    if (format == "ascii" || format.empty()) {
      out.ascii = true;
      std::size_t i = 0;
      const std::string& t = a.text;
      while (i < t.size()) {
        while (i < t.size() && std::isspace(static_cast<unsigned char>(t[i]))) ++i;
        const std::size_t b = i;
        while (i < t.size() && !std::isspace(static_cast<unsigned char>(t[i]))) ++i;
        if (i > b) {
          if (out.length < want) out.words.push_back(t.substr(b, i - b));
          ++out.length;
        }
      }
      return out;
    }
    std::string raw;  // header and data, as bytes, for the raw appended case: a view
    const bool appended = format == "appended";
    if (!appended && format != "binary") fail(a.at, what + ": format '" + format + "'");
    const std::string* src = &a.text;
    std::size_t pos = 0;
    bool base64 = true;
    if (appended) {
      if (appended_ == std::string::npos) fail(a.at, what + ": appended data but no AppendedData");
      const std::uint64_t off = number(attr(a, "offset"), a.at, what + " offset");
      if (off > appended_end_ - appended_) fail(a.at, what + ": offset " + std::to_string(off) + " is past the appended data");
      src = &s_;
      pos = appended_ + std::size_t(off);
      base64 = appended_base64_;
    }
    const unsigned hs = header_size_;
    const std::size_t end = appended ? appended_end_ : src->size();
    // That `n` bytes of `part` are there from pos (bytes base64 holds from it, or bytes left).
    auto need_bytes = [&](u128 n, u128 held, const char* part) {
      if (n > held)
        fail(a.at, what + ": its " + part + " needs " + std::to_string(std::uint64_t(n)) +
                       (base64 ? " bytes but the base64 data holds " : " bytes but only ") +
                       std::to_string(std::uint64_t(held)) + (base64 ? "" : " are left"));
    };
    auto take = [&](u128 n, const char* part) -> std::string {
      if (base64) {
        std::string d = decode(*src, pos, n, !appended);
        need_bytes(n, d.size(), part);
        return d;
      }
      need_bytes(n, end - pos, part);
      std::string d = src->substr(pos, std::size_t(n));
      pos += std::size_t(n);
      return d;
    };
    // The same check without copying or decoding, for the data of an appended array (its last
    // part: pos is not moved on). Inline, the array's own text is decoded: linear in the file.
    auto present = [&](u128 n, const char* part) {
      if (base64 && !appended) (void)take(n, part);
      else need_bytes(n, base64 ? base64_bytes_from(pos) : end - pos, part);
    };
    if (compressor_.empty()) {
      if (base64) {
        // One base64 stream: the header, then the data; appended, only the header and the
        // bytes wanted are decoded, and the length is checked against base64_bytes_from.
        const std::size_t start = pos;
        const std::string d = decode(*src, pos, appended ? hs + want : u128(end) * 3, !appended);
        const u128 held = appended ? base64_bytes_from(start) : d.size();
        if (held < hs) fail(a.at, what + ": its header needs " + std::to_string(hs) + " bytes");
        out.length = word(d, 0, hs);
        if (out.length > held - hs)
          fail(a.at, what + ": its header says " + std::to_string(std::uint64_t(out.length)) +
                         " bytes but the base64 data holds " + std::to_string(std::uint64_t(held - hs)));
        if (want) out.data = d.substr(hs, std::size_t(std::min(out.length, want)));
      } else {
        const std::string h = take(hs, "header");
        out.length = word(h, 0, hs);
        need_bytes(out.length, end - pos, "data");
        if (want) out.data = src->substr(pos, std::size_t(std::min(out.length, want)));
      }
      return out;
    }
    // Compressed: a header [blocks, block size, last block size, compressed sizes...], encoded
    // on its own, then the compressed blocks.
    const std::string h3 = base64 ? std::string() : take(3 * hs, "header");
    std::string h;
    if (base64) {
      std::size_t probe = pos;
      const std::string first = decode(*src, probe, 3 * hs, !appended);
      if (first.size() < 3 * hs) fail(a.at, what + ": its compression header is cut short");
      const std::uint64_t nb = word(first, 0, hs);
      if (u128(nb) * hs > u128(end - pos)) fail(a.at, what + ": " + std::to_string(nb) + " compressed blocks cannot fit");
      h = take(u128(3 + nb) * hs, "compression header");
    } else {
      const std::uint64_t nb = word(h3, 0, hs);
      if (u128(nb) * hs > u128(end - pos)) fail(a.at, what + ": " + std::to_string(nb) + " compressed blocks cannot fit");
      h = h3 + take(u128(nb) * hs, "compression header");
    }
    const std::uint64_t nb = word(h, 0, hs), bs = word(h, hs, hs), last = word(h, 2 * hs, hs);
    // VTK divides by the block size (a 0 ended the process with SIGFPE: found by the fuzz pass)
    // and sizes its buffers by it, so a last block larger than the others is refused too.
    if (nb > 0 && bs == 0) fail(a.at, what + ": its compression header gives a block size of 0");
    if (last > bs)
      fail(a.at, what + ": its last compressed block (" + std::to_string(last) +
                     " bytes) is larger than the block size (" + std::to_string(bs) + ")");
    u128 compressed = 0;
    std::vector<std::uint64_t> sizes(nb);
    for (std::uint64_t i = 0; i < nb; ++i) compressed += sizes[i] = word(h, std::size_t((3 + i) * hs), hs);
    out.length = nb == 0 ? 0 : u128(nb - 1) * bs + (last ? last : bs);
    // zlib expands at most 1032 to 1: a larger claim is not in the file.
    if (out.length > compressed * 1032 + 64 * u128(nb))
      fail(a.at, what + ": " + std::to_string(std::uint64_t(out.length)) +
                     " bytes claimed from " + std::to_string(std::uint64_t(compressed)) + " compressed");
    if (!want) {
      present(compressed, "compressed data");
      return out;
    }
    const std::string z = take(compressed, "compressed data");
    {
      std::size_t at = 0;
      for (std::uint64_t i = 0; i < nb && u128(out.data.size()) < want; ++i) {
        const u128 n = i + 1 == nb && last ? last : bs;
        // Only the bytes wanted are kept, streamed through a small buffer: the block size is
        // the header's claim, and a buffer of it (6 GB for an 8 MB file) was made before a byte
        // was known to be there. A block wanted whole must give exactly its n bytes.
        const u128 keep = std::min(n, want - u128(out.data.size()));
        if (!inflate_prefix(z.data() + at, sizes[i], n, std::size_t(keep), out.data))
          fail(a.at, what + ": compressed block " + std::to_string(i) + " does not decompress to its " +
                         std::to_string(std::uint64_t(n)) + " bytes");
        at += std::size_t(sizes[i]);
      }
    }
    return out;
  }

  // Inflates the zlib stream of `size` bytes at `z`, a block of `n` bytes, appending its first
  // `keep` bytes to `out`. True when they are there and, if keep is all of n, when the stream
  // gives exactly n bytes and ends. Never holds more than `keep` bytes and a 64 KiB buffer.
  static bool inflate_prefix(const char* z, std::uint64_t size, u128 n, std::size_t keep,
                             std::string& out) {
    z_stream zs{};
    if (inflateInit(&zs) != Z_OK) return false;
    struct End {
      z_stream& s;
      ~End() { inflateEnd(&s); }
    } end{zs};
    char buf[1 << 16];
    u128 got = 0;
    const Bytef* next = reinterpret_cast<const Bytef*>(z);
    std::uint64_t left = size;
    for (;;) {
      if (zs.avail_in == 0 && left > 0) {
        const uInt chunk = uInt(std::min<std::uint64_t>(left, 1u << 30));
        zs.next_in = const_cast<Bytef*>(next);
        zs.avail_in = chunk;
        next += chunk;
        left -= chunk;
      }
      zs.next_out = reinterpret_cast<Bytef*>(buf);
      zs.avail_out = sizeof buf;
      const int r = inflate(&zs, Z_NO_FLUSH);
      if (r != Z_OK && r != Z_STREAM_END && r != Z_BUF_ERROR) return false;
      const std::size_t produced = sizeof buf - zs.avail_out;
      if (got < keep) out.append(buf, std::size_t(std::min<u128>(produced, keep - got)));
      got += produced;
      if (got > n) return false;
      if (keep < n && got >= keep) return true;  // the rest of the block is not wanted
      if (r == Z_STREAM_END) return got == n;
      if (r == Z_BUF_ERROR && zs.avail_in == 0 && left == 0) return false;  // cut short
    }
  }

  // The array must hold `tuples` tuples; returns the number of values VTK will hold.
  u128 need(const XmlArray& a, std::uint64_t tuples, const std::string& what) const {
    const std::string type = attr(a, "type");
    // Strings take at least their terminating byte each (in ASCII, a word: the character codes
    // are written as numbers), bits an eighth; an unknown type is held to a byte a value.
    const unsigned ws = std::max(word_size(type), 1u);
    const bool bits = type == "Bit";
    const std::string nc_text = attr(a, "NumberOfComponents");
    const std::uint64_t nc = nc_text.empty() ? 1 : number(nc_text, a.at, what + " NumberOfComponents");
    if (nc < 1 || nc > 4096) fail(a.at, what + ": " + nc_text + " components");
    const u128 values = u128(tuples) * nc;
    const Block b = block(a, 0);
    const u128 have = bits ? 8 * b.length : b.ascii ? b.length : b.length / ws;
    if (have < values)
      fail(a.at, what + ": " + std::to_string(std::uint64_t(values)) + " values are needed but the array holds " +
                     std::to_string(std::uint64_t(have)));
    return values;
  }

  std::vector<long long> integers(const XmlArray& a, std::uint64_t n) const {
    const std::string type = attr(a, "type");
    const unsigned ws = word_size(type);
    const bool is_signed = type[0] == 'I';
    if (ws == 0 || type[0] == 'F') fail(a.at, "cell offsets of type '" + type + "'");
    const Block b = block(a, u128(n) * ws);  // n values' bytes (in ASCII, at least n words)
    std::vector<long long> out(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (b.ascii) {
        const std::string& w = b.words[i];
        const auto r = std::from_chars(w.data(), w.data() + w.size(), out[i]);
        if (r.ec != std::errc() || r.ptr != w.data() + w.size())
          fail(a.at, "cell offset " + std::to_string(i) + " '" + w + "' is not an integer");
      } else {
        std::uint64_t u = word(b.data, i * ws, ws);
        if (is_signed && ws < 8 && (u >> (8 * ws - 1)) & 1) u |= ~std::uint64_t(0) << (8 * ws);
        out[i] = static_cast<long long>(u);
      }
      if (out[i] < 0) fail(a.at, "cell offset " + std::to_string(i) + " is negative");
    }
    return out;
  }
};
}  // namespace

std::string check_legacy_vtk(const std::string& bytes, const std::string& path) {
  return Legacy(bytes, path).run();
}

void check_vtp(const std::string& bytes, const std::string& path) {
  Vtp(bytes, path).run();
}

}  // namespace meshlit::detail
