// The structural check of XML .vtp files before VTK 9.1 reads them (vtk_check.hpp). No VTK
// here: the rules restate what VTK's XML readers do with the bytes, so that only a file whose
// every count is backed by its bytes gets there.

#include "meshio/vtk_check.hpp"

#include <zlib.h>

#include <algorithm>
#include <cctype>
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

  std::string run() {
    scan();
    if (!root_seen_) return {};  // not a VTKFile: VTK's own error says so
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
        // VTK's reader drops points that are not numbers, and the mesh looked empty.
        const std::string type = attr(*a, "type");
        if (type == "String" || type == "Bit")
          fail(a->at, "the Points array is of type '" + type + "': points must be numbers");
        no_id_type(*a, "Points");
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
        no_id_type(*off, std::string(kCells[c]) + " offsets");
        no_id_type(*conn, std::string(kCells[c]) + " connectivity");
        values += need(*off, pc.cells[c], std::string(kCells[c]) + " offsets");
        const std::vector<long long> o = integers(*off, pc.cells[c]);
        long long prev = 0;
        for (std::size_t i = 0; i < o.size(); ++i) {
          if (o[i] < prev)
            fail(off->at, std::string(kCells[c]) + " offset " + std::to_string(i) + " is " +
                              std::to_string(o[i]) + ", below the one before");
          prev = o[i];
        }
        u128 held = 0;
        values += need(*conn, std::uint64_t(prev), std::string(kCells[c]) + " connectivity", &held);
        // VTK makes the cells from the offsets and drops the connectivity's rest without a word.
        if (held != u128(prev))
          fail(off->at, std::string(kCells[c]) + ": the last offset is " + std::to_string(prev) +
                            " but the connectivity holds " + std::to_string(std::uint64_t(held)) +
                            " indices");
      }
      // The normals the file names must be there, as normals: VTK leaves a missing array or
      // one of 2 components unset without an error, and the file's normals were dropped.
      if (pc.has_normals) {
        const XmlArray* n = find("PointData", pc.normals.c_str());
        if (!n) fail(pc.point_data_at, "PointData Normals=\"" + pc.normals + "\" names no array of the piece's PointData");
        const std::string nc = attr(*n, "NumberOfComponents"), type = attr(*n, "type");
        if (nc != "3")  // exactly "3", as the Points check asks ("3 " is refused by both)
          fail(n->at, "the Normals array '" + pc.normals + "' has NumberOfComponents=\"" +
                          (nc.empty() ? "1" : nc) + "\" (normals have \"3\")");
        if (type == "String" || type == "Bit")
          fail(n->at, "the Normals array '" + pc.normals + "' is of type '" + type + "': normals must be numbers");
      }
      for (std::size_t i = first; i < last; ++i) {
        const XmlArray& a = arrays_[i];
        if (a.piece != p) continue;
        if (a.section == "PointData" || a.section == "CellData")
          no_id_type(a, a.section + " " + attr(a, "Name"));
        if (a.section == "PointData")
          values += need(a, pc.points, "PointData " + attr(a, "Name"));
        if (a.section == "CellData")
          values += need(a, pc.cells[0] + pc.cells[1] + pc.cells[2] + pc.cells[3],
                         "CellData " + attr(a, "Name"));
      }
    }
    // Every other array (FieldData's, or one in a section VTK does not size by the piece):
    // VTK sizes a FieldData array by its NumberOfTuples, which must be backed like the rest.
    for (const XmlArray& a : arrays_) {
      if (a.piece != std::string::npos && sized_by_piece(a.section)) continue;
      const std::string what = attr(a, "Name").empty() ? a.section : a.section + " " + attr(a, "Name");
      // VTK makes the array from its type even where it reads none of its values: with no
      // type, or one it does not know, it crashed (a fuzz run).
      check_type(a, what);
      const auto it = a.attr.find("NumberOfTuples");
      if (it == a.attr.end()) continue;  // VTK reads none of its values
      const std::uint64_t tuples = number(it->second, a.at, what + " NumberOfTuples");
      if (tuples > std::uint64_t(std::numeric_limits<int>::max()))
        fail(a.at, what + ": NumberOfTuples " + it->second + " is more than the " +
                       std::to_string(std::numeric_limits<int>::max()) + " VTK's reader takes");
      values += need(a, tuples, what);
    }
    check_memory(path_, values, points, faces, elements_);
    // VTK 9.1 makes a multi-piece output's point and cell arrays from the first piece's and
    // fills them from each later piece by position, unchecked: a String array filled from a
    // Float32 one crashed it, and a later piece without the first's Normals left them unset.
    for (const char* section : {"PointData", "CellData"}) {
      auto layout = [&](std::size_t p) {  // each piece's own run of arrays_, as above
        std::vector<std::string> out;
        const std::size_t last = p + 1 < pieces_.size() ? pieces_[p + 1].first_array : arrays_.size();
        for (std::size_t i = pieces_[p].first_array; i < last; ++i) {
          const XmlArray& a = arrays_[i];
          if (a.piece != p || a.section != section) continue;
          const std::string nc = attr(a, "NumberOfComponents");
          out.push_back("'" + attr(a, "Name") + "' (" + attr(a, "type") + ", " +
                        (nc.empty() || nc == "1" ? "1 component" : nc + " components") + ")");
        }
        return out;
      };
      const std::vector<std::string> first = pieces_.empty() ? std::vector<std::string>() : layout(0);
      for (std::size_t p = 1; p < pieces_.size(); ++p) {
        const std::vector<std::string> here = layout(p);
        for (std::size_t k = 0; k < std::max(here.size(), first.size()); ++k)
          if (k >= here.size() || k >= first.size() || here[k] != first[k])
            fail(pieces_[p].at, "piece " + std::to_string(p) + "'s " + section + " array " +
                                    std::to_string(k) + " is " + (k < here.size() ? here[k] : "missing") +
                                    " where the first piece's is " + (k < first.size() ? first[k] : "missing") +
                                    " (VTK fills every piece's arrays from the first's, by position)");
      }
    }
    // The active normals are the first piece's: a later piece naming others (or none) lost them.
    for (std::size_t p = 1; p < pieces_.size(); ++p) {
      const Piece &a = pieces_[0], &b = pieces_[p];
      if (a.has_normals != b.has_normals || a.normals != b.normals)
        fail(b.has_normals ? b.point_data_at : b.at,
             "piece " + std::to_string(p) + "'s PointData names " +
                 (b.has_normals ? "Normals=\"" + b.normals + "\"" : "no Normals") + " where the first piece's names " +
                 (a.has_normals ? "Normals=\"" + a.normals + "\"" : "none") +
                 " (VTK takes the normals every piece is read with from the first)");
    }
    // A CellData array VTK cannot read (a word that is not a number) sends VTK 9.1 to an error
    // message naming the piece's PointData element, which it dereferences whether there is one
    // or not (SIGSEGV): such a piece gets an empty PointData, which changes nothing else.
    std::string patched;
    std::size_t copied = 0;
    for (const Piece& pc : pieces_) {
      if (!pc.cell_data || pc.point_data || pc.body == std::string::npos) continue;
      patched.append(s_, copied, pc.body - copied);
      patched += "<PointData></PointData>";
      copied = pc.body;
    }
    if (copied > 0) patched.append(s_, copied, std::string::npos);
    return patched;
  }

 private:
  struct Piece {
    std::uint64_t points = 0, cells[4] = {0, 0, 0, 0};
    std::size_t at = 0;
    std::size_t first_array = 0;  // its arrays are arrays_[first_array] to the next piece's
    std::size_t body = std::string::npos;  // just past its start tag (npos: <Piece .../>)
    bool point_data = false, cell_data = false;  // it has a PointData, a CellData element
    std::string normals;  // its PointData's Normals attribute: the active normals' array name
    bool has_normals = false;
    std::size_t point_data_at = 0;
    std::map<std::string, std::size_t> sections;  // its Points, Polys, PointData...: where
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
      if (text_depth != 0 && open.size() == text_depth) {
        // A character reference ("&#32;") is one word here and two values to VTK.
        const std::size_t amp = s_.find('&', p);
        if (amp < lt) fail(amp, "a character or entity reference in an array's data");
        arrays_.back().text.append(s_, p, lt - p);
      }
      if (s_.compare(lt, 4, "<!--") == 0) {
        const std::size_t e = s_.find("-->", lt + 4);
        if (e == std::string::npos) fail(lt, "a comment that never ends");
        p = e + 3;
        continue;
      }
      // A DOCTYPE may declare entities, which the XML parser VTK uses expands into markup
      // (a Piece, a CellData) this check never sees: VTK never writes one (a review: SIGSEGV).
      if (s_.compare(lt, 9, "<!DOCTYPE") == 0)
        fail(lt, "a DOCTYPE (its entities would be read as markup this check does not see)");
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
      static const char* kSections[7] = {"Points", "Verts", "Lines", "Strips", "Polys",
                                         "PointData", "CellData"};
      if (parent == "Piece" && piece_depth == open.size() &&
          std::find_if(std::begin(kSections), std::end(kSections),
                       [&](const char* k) { return name == k; }) != std::end(kSections)) {
        // VTK reads the last of each in a piece, the check the first: a second one was never
        // checked (short base64 read past, invented points, normals lost).
        auto [it, first] = pieces_.back().sections.emplace(name, lt);
        if (!first)
          fail(lt, "a second <" + name + "> in one piece (VTK would read only the last; the first is at line " +
                       std::to_string(line_of(it->second)) + ")");
      }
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
        if (!empty) pc.body = gt + 1;
        pieces_.push_back(pc);
        if (!empty) piece_depth = open.size() + 1;
      } else if ((name == "PointData" || name == "CellData") && parent == "Piece" &&
                 piece_depth == open.size()) {
        Piece& pc = pieces_.back();
        (name == "PointData" ? pc.point_data : pc.cell_data) = true;
        if (name == "PointData" && attrs.count("Normals")) {
          pc.has_normals = true;
          pc.normals = attrs["Normals"];
          pc.point_data_at = lt;
        }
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

  // A type VTK's XML reader does not know: for a FieldData array it read past the data and
  // crashed (no type at all is what its writer gives a vtkVariantArray).
  void check_type(const XmlArray& a, const std::string& what) const {
    const std::string type = attr(a, "type");
    if (type.empty()) fail(a.at, what + " has no type");
    if (word_size(type) == 0 && type != "String" && type != "Bit" && type != "IdType")
      fail(a.at, what + ": type '" + type + "' is not one of VTK's XML data types");
  }

  // The array must hold `tuples` tuples; returns the number of values VTK will hold.
  // An IdType array in a piece: VTK 9.1's XML reader then reads none of the piece, without an
  // error, and the file looked empty ("no points"). (In FieldData it reads.)
  void no_id_type(const XmlArray& a, const std::string& what) const {
    if (attr(a, "type") == "IdType")
      fail(a.at, what + ": type 'IdType' in a piece, which VTK 9.1's XML reader does not read "
                        "(write Int64)");
  }

  // `held`, when given, gets the values the data holds (what `have` counts below).
  u128 need(const XmlArray& a, std::uint64_t tuples, const std::string& what,
            u128* held = nullptr) const {
    const std::string type = attr(a, "type");
    check_type(a, what);
    // Strings take at least their terminating byte each (in ASCII, a word: the character codes
    // are written as numbers), bits an eighth.
    const unsigned ws = std::max(word_size(type), 1u);
    const bool bits = type == "Bit";
    const std::string nc_text = attr(a, "NumberOfComponents");
    const std::uint64_t nc = nc_text.empty() ? 1 : number(nc_text, a.at, what + " NumberOfComponents");
    if (nc < 1 || nc > 4096) fail(a.at, what + ": " + nc_text + " components");
    const u128 values = u128(tuples) * nc;
    const Block b = block(a, 0);
    const u128 have = bits ? 8 * b.length : b.ascii ? b.length : b.length / ws;
    if (held) *held = have;
    if (have < values)
      fail(a.at, what + ": " + std::to_string(std::uint64_t(values)) + " values are needed but the array holds " +
                     std::to_string(std::uint64_t(have)));
    if (type == "String") {
      // VTK 9.1 splits a String array's bytes at each 0 byte (in ASCII, each 0 among the
      // character codes), one string each. Any count of strings but the array's own crashed
      // it, fewer or more (segfaults in vtkXMLDataReader::ReadPieceData and, for FieldData,
      // vtkXMLReader::ReadArrayValues: a hunt, a review). An ASCII word must be a character
      // code (VTK reads 256 as a 0, and stops at a word it cannot read), so that the count
      // here is VTK's. The data is held to be counted, as VTK holds it: both must fit.
      u128 ends = 0;
      if (b.ascii) {
        const std::string& t = a.text;
        for (std::size_t i = 0; i < t.size();) {
          while (i < t.size() && std::isspace(static_cast<unsigned char>(t[i]))) ++i;
          const std::size_t w = i;
          while (i < t.size() && !std::isspace(static_cast<unsigned char>(t[i]))) ++i;
          if (i == w) break;
          long long v = 0;
          const auto r = std::from_chars(t.data() + w, t.data() + i, v);
          if (r.ec != std::errc() || r.ptr != t.data() + i || v < -128 || v > 255)
            fail(a.at, what + ": '" + t.substr(w, std::min<std::size_t>(i - w, 40)) +
                           "' is not a character code (-128 to 255) of a String array");
          if (v == 0) ++ends;
        }
      } else {
        const std::size_t have = available_memory();
        if (have > 0 && 2 * b.length + 48 * values > u128(0.8 * double(have)))
          fail(a.at, what + ": its " + std::to_string(std::uint64_t(b.length >> 20)) +
                         " MiB of strings need more memory than the " + std::to_string(have >> 20) +
                         " MiB available");
        const Block all = block(a, b.length);
        ends = u128(std::count(all.data.begin(), all.data.end(), '\0'));
      }
      if (ends != values)
        fail(a.at, what + ": " + std::to_string(std::uint64_t(values)) +
                       (values == 1 ? " string is" : " strings are") + " needed but the array has " +
                       std::to_string(std::uint64_t(ends)) + " (each ends with a 0 byte)");
    }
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

std::string check_vtp(const std::string& bytes, const std::string& path) {
  return Vtp(bytes, path).run();
}

}  // namespace meshlit::detail
