#include "lighting/mtl.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <optional>
#include <cmath>
#include <sstream>

#include "meshio/errors.hpp"
#include "meshio/read.hpp"

namespace meshlit {

MaterialOverrides parse_mtl(const std::string& text, const std::string& name) {
  MaterialOverrides m;
  // Lines end in LF, CRLF or a lone CR (old Mac files), as in the mesh formats: a lone CR
  // becomes a LF, and a CRLF's CR goes below.
  std::string lines = text;
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i] == '\r' && (i + 1 == lines.size() || lines[i + 1] != '\n')) lines[i] = '\n';
  std::istringstream in(lines);
  std::string line;
  std::size_t number = 0, materials = 0;
  double dissolve = 1;
  bool have_dissolve = false;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream w(line);
    std::string kw;
    if (!(w >> kw) || kw[0] == '#') continue;
    if (kw == "newmtl") {
      if (++materials > 1) break;  // the first material only
      continue;
    }
    if (materials == 0) continue;
    const std::string where = "line " + std::to_string(number);
    auto numbers = [&](int n, double lo, double hi, const char* range) {
      std::vector<double> v;
      std::string tok;
      while (w >> tok) {
        double x = 0;
        const char* b = tok.data() + (tok[0] == '+' ? 1 : 0);
        auto [p, ec] = std::from_chars(b, tok.data() + tok.size(), x);
        if (ec != std::errc() || p != tok.data() + tok.size() || !std::isfinite(x))
          throw InputError(name, where, kw + ": expected a number, found '" + tok + "'");
        if (x < lo || x > hi) throw InputError(name, where, kw + ": " + tok + " is not " + range);
        v.push_back(x);
      }
      if (int(v.size()) != n)
        throw InputError(name, where,
                         kw + ": expected " + std::to_string(n) + " number" + (n > 1 ? "s" : ""));
      return v;
    };
    // r g b, or r alone (g = b = r), or xyz X Y Z (or X alone); nullopt for a spectral curve.
    auto rgb = [&]() -> std::optional<Rgba> {
      std::string rest, first;
      std::getline(w, rest);
      std::istringstream r(rest);
      r >> first;
      if (first == "spectral") return std::nullopt;
      const bool xyz = first == "xyz";
      if (xyz) std::getline(r, rest);  // the numbers after the keyword
      std::istringstream count(rest);
      int n = 0;
      for (std::string t; count >> t;) ++n;
      w.clear();
      w.str(rest);  // what numbers() reads
      std::vector<double> v =
          numbers(n == 1 ? 1 : 3, 0, xyz ? HUGE_VAL : 1, xyz ? ">= 0" : "in [0, 1]");
      if (v.size() == 1) v = {v[0], v[0], v[0]};
      if (xyz) {
        // Past 1e300 the products overflow and inf - inf is NaN: the conversion is linear, so
        // it runs on the values divided by the largest and the result is scaled back (finite
        // times finite, at worst inf, which the clamp takes to 1).
        const double big = std::max({v[0], v[1], v[2]});
        const double s = big > 1e300 ? big : 1.0;
        const double X = v[0] / s, Y = v[1] / s, Z = v[2] / s;
        v = {3.2404542 * X - 1.5371385 * Y - 0.4985314 * Z,
             -0.9692660 * X + 1.8760108 * Y + 0.0415560 * Z,
             0.0556434 * X - 0.2040259 * Y + 1.0572252 * Z};
        for (double& c : v) c = std::clamp(c * s, 0.0, 1.0);
      }
      return Rgba(v[0], v[1], v[2], 1);
    };
    auto set = [&](std::optional<Rgba>& field) {
      if (std::optional<Rgba> c = rgb()) field = c;
    };
    if (kw == "Ka")
      set(m.ambient);
    else if (kw == "Kd")
      set(m.diffuse);
    else if (kw == "Ks")
      set(m.specular);
    else if (kw == "Ke")
      set(m.emissive);
    else if (kw == "Ns")
      m.shininess = numbers(1, 0, HUGE_VAL, ">= 0")[0];
    else if (kw == "d") {
      dissolve = numbers(1, 0, 1, "in [0, 1]")[0];
      have_dissolve = true;
    } else if (kw == "Tr") {
      dissolve = 1 - numbers(1, 0, 1, "in [0, 1]")[0];
      have_dissolve = true;
    }
  }
  if (have_dissolve) {
    Rgba d = m.diffuse.value_or(Material{}.diffuse);
    d.a = dissolve;
    m.diffuse = d;
  }
  return m;
}

MaterialOverrides read_mtl_file(const std::string& path) {
  return parse_mtl(read_file_bytes(path), path);
}

std::string material_library_path(const std::string& obj_path, const std::string& mtllib) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(obj_path).parent_path();
  auto there = [&](const std::string& name) {
    std::error_code ec;
    return !name.empty() && fs::exists(dir / name, ec);
  };
  if (there(mtllib)) return (dir / mtllib).string();
  std::istringstream names(mtllib);
  for (std::string name; names >> name;)
    if (there(name)) return (dir / name).string();
  return "";
}

MaterialOverrides read_mtl_for(const std::string& obj_path, const std::string& library) {
  try {
    return read_mtl_file(library);
  } catch (const InputError& e) {
    throw InputError(obj_path, "mtllib", std::string("material library ") + e.what());
  }
}

}  // namespace meshlit
