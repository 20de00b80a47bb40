#include "lighting/study.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

#include "lighting/study_internal.hpp"
#include "meshio/normals.hpp"

namespace meshlit {

// ---------------------------------------------------------------- the CSV

ChoiceColumns choice_columns(const std::string& study, const std::string& choice) {
  ChoiceColumns c;
  auto unknown = [&] {
    return std::invalid_argument("choice_columns: no choice '" + choice + "' in study '" + study +
                                 "'");
  };
  if (study == "normals") {
    if (choice.rfind("peer:", 0) == 0) {
      c.implementation = choice.substr(5);
      if (c.implementation != "OpenMesh update_normals" &&
          c.implementation != "vtkPolyDataNormals")
        throw unknown();
      return c;
    }
    // face+weighting+precision[+creaseN]
    std::vector<std::string> part;
    std::stringstream ss(choice);
    for (std::string s; std::getline(ss, s, '+');) part.push_back(s);
    FaceNormalMethod fm;
    VertexWeighting w;
    if (part.size() < 3 || part.size() > 4 || !parse(part[0], fm) || !parse(part[1], w) ||
        (part[2] != "float" && part[2] != "double") ||
        (part.size() == 4 && (part[3].rfind("crease", 0) != 0 || part[3].size() == 6)))
      throw unknown();
    c.face = part[0];
    c.weighting = part[1];
    c.precision = part[2];
    c.crease = part.size() == 4 ? part[3].substr(6) : "off";
    c.implementation = "meshlit";
    return c;
  }
  if (study.rfind("image ", 0) == 0) {
    c.samples = "0";
    if (choice == "peer:VTK stock mapper (gouraud)") {
      c.shading = "gouraud";  // VTK's own lighting and normals: the rest is not meshlit's to name
      c.implementation = "VTK stock mapper";
      return c;
    }
    // What the renderer computes with the scene's defaults (NormalSettings): Newell faces,
    // uniform vertex weights, in double, no creases; flat shading needs no vertex normals.
    c.face = "newell";
    c.precision = "double";
    c.crease = "off";
    c.highlight = "blinn";
    c.implementation = "meshlit";
    if (choice == "flat")
      c.shading = "flat";
    else if (choice == "gouraud" || choice == "gouraud (lighting cpu)")
      c.shading = "gouraud";
    else if (choice == "phong" || choice == "phong+phong highlight")
      c.shading = "phong";
    else
      throw unknown();
    if (c.shading != "flat") c.weighting = "uniform";
    if (choice == "phong+phong highlight") c.highlight = "phong";
    if (choice == "gouraud (lighting cpu)") c.implementation = "meshlit (lighting on the cpu)";
    return c;
  }
  if (study == "multisampling") {
    const std::size_t sp = choice.find(' ');
    if (sp == std::string::npos || choice.substr(sp) != " samples" || sp == 0 ||
        choice.find_first_not_of("0123456789") != sp)
      throw unknown();
    c.samples = choice.substr(0, sp);
    c.implementation = "meshlit";  // an emissive sphere: nothing is lit, so no shading to name
    return c;
  }
  if (study == "robustness") {
    const bool newell = choice.find("Newell") != std::string::npos;
    if (choice == "naive cross" || choice == "naive cross (float)" ||
        choice == "Newell at the origin")
      c.implementation = "naive";
    else if (choice == "meshlit cross" || choice == "meshlit Newell")
      c.implementation = "meshlit";
    else
      throw unknown();
    c.face = newell ? "newell" : "cross";
    c.precision = choice == "naive cross (float)" ? "float" : "double";
    return c;
  }
  throw unknown();
}

std::string study_csv(const std::vector<StudyRow>& rows) {
  std::ostringstream csv;
  csv << "study,shading,highlight,face,weighting,precision,crease,samples,implementation,"
         "subject,faces,metric,value,ms\n";
  auto field = [&](const std::string& s) -> std::ostringstream& {
    // No quoting: a field that needed it would be a study's naming mistake.
    if (s.find_first_of(",\"\n") != std::string::npos)
      throw std::invalid_argument("study_csv: a field needs quoting: " + s);
    csv << s << ",";
    return csv;
  };
  char v[64], t[64], n[64];
  for (const StudyRow& r : rows) {
    const ChoiceColumns c = choice_columns(r.study, r.choice);
    std::snprintf(v, sizeof v, "%.6g", r.value);
    std::snprintf(t, sizeof t, "%.6g", r.ms);
    std::snprintf(n, sizeof n, "%.15g", r.resolution);
    for (const std::string* s : {&r.study, &c.shading, &c.highlight, &c.face, &c.weighting,
                                 &c.precision, &c.crease, &c.samples, &c.implementation,
                                 &r.subject})
      field(*s);
    csv << n << "," << r.metric << "," << v << "," << t << "\n";
  }
  return csv.str();
}

std::vector<std::pair<double, double>> pareto_front(std::vector<std::pair<double, double>> pts) {
  std::sort(pts.begin(), pts.end());
  std::vector<std::pair<double, double>> front;
  for (const auto& p : pts)
    if (front.empty() || p.second < front.back().second) front.push_back(p);
  return front;
}

// ---------------------------------------------------------------- report: robustness, advice

namespace {

std::string fmt(double v, int digits = 3) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string deg_or_lost(double v) { return std::isnan(v) ? "lost" : fmt(v, 2); }

std::string robustness_section(const std::vector<StudyRow>& rows) {
  std::vector<std::string> cases;
  std::map<std::pair<std::string, std::string>, const StudyRow*> at;  // (case, form)
  for (const StudyRow& r : rows)
    if (r.study == "robustness") {
      if (std::find(cases.begin(), cases.end(), r.subject) == cases.end())
        cases.push_back(r.subject);
      at[{r.subject, r.choice}] = &r;
    }
  if (cases.empty()) return "";
  std::ostringstream md;
  md << "## What robustness costs\n\nOne polygon per case, turned to a generic attitude. "
        "The forms: the *naive cross* (p1 - p0) x (p2 - p0) divided by its length, in double and "
        "on float coordinates; *Newell at the origin*, the textbook sum of p_i x p_(i+1) over the "
        "edges; and meshlit's (meshio/normals.cpp): *meshlit cross* is the triangle of the "
        "first three vertices and *meshlit Newell* the sum of the fan triangles (p0, p_i, "
        "p_(i+1)), each triangle taken at the corner opposite its longest edge (its two "
        "shortest edges, the best-conditioned pair) in coordinates relative to that corner, and "
        "for a polygon, or a triangle whose |N|^2 leaves [1e-280, 1e280], divided first by the "
        "polygon's extent; the unit vector is taken after dividing by the largest component. "
        "Error: the angle in degrees to the exact normal of the very same double points (the "
        "Newell sum, or the first triangle's cross product, computed without rounding by "
        "`exact_newell_unit`, rounded once; its own error is about 1e-14 degrees); *lost*: the "
        "form gave zero, infinity or NaN. Time: ms per million faces, every form in this run on "
        "the same 4096 copies of the face, each writing one unit normal per face (median of "
        "runs).\n\n";
  auto table = [&](bool time) {
    md << "| case |";
    for (const char* f : kRobustnessForms) md << " " << f << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < std::size(kRobustnessForms); ++i) md << "---|";
    md << "\n";
    for (const std::string& c : cases) {
      md << "| " << c << " |";
      for (const char* f : kRobustnessForms) {
        const auto it = at.find({c, f});
        md << " " << (it == at.end() ? "-" : time ? fmt(it->second->ms) : deg_or_lost(it->second->value))
           << " |";
      }
      md << "\n";
    }
    md << "\n";
  };
  md << "### Error (degrees)\n\n";
  table(false);
  md << "### Time (ms per million faces)\n\n";
  table(true);
  // The sentences from the same numbers.
  md << "**In plain words.** ";
  const std::string& ordinary = cases.front();
  auto ms = [&](const std::string& c, const char* f) {
    const auto it = at.find({c, f});
    return it == at.end() ? 0.0 : it->second->ms;
  };
  if (ms(ordinary, "naive cross") > 0)
    md << "On the " << ordinary << " meshlit's cross costs "
       << fmt(ms(ordinary, "meshlit cross") / ms(ordinary, "naive cross"), 2)
       << "x the naive cross and meshlit's Newell "
       << fmt(ms(ordinary, "meshlit Newell") / ms(ordinary, "naive cross"), 2) << "x; ";
  for (const char* f : kRobustnessForms) {
    std::vector<std::string> lost;
    double worst = 0;
    for (const std::string& c : cases) {
      const auto it = at.find({c, f});
      if (it == at.end()) continue;
      if (std::isnan(it->second->value))
        lost.push_back(c);
      else
        worst = std::max(worst, it->second->value);
    }
    md << f << " loses ";
    if (lost.empty()) md << "no case";
    for (std::size_t i = 0; i < lost.size(); ++i) md << (i ? ", " : "") << "the " << lost[i];
    md << " (worst error elsewhere " << fmt(worst, 2) << "°); ";
  }
  md << "so the cost of meshlit's forms is paid on every face, and what it buys is the hard "
        "cases: nothing lost, and the error of the best-conditioned corner.\n\n";
  return md.str();
}

// The cheapest of the candidates within the limit: candidates (label, ms, error).
struct Candidate {
  std::string label;
  double ms = 0, error = 0;
};
std::string cheapest(const std::vector<Candidate>& c, double limit, const std::string& unit) {
  const Candidate* best = nullptr;
  for (const Candidate& x : c)
    if (!std::isnan(x.error) && x.error <= limit && (!best || x.ms < best->ms)) best = &x;
  if (!best) return "none within the limit";
  return "**" + best->label + "** (" + fmt(best->error, 2) + unit + ", " + fmt(best->ms, 3) +
         " ms)";
}

std::string which_setting_when(const std::vector<StudyRow>& rows) {
  std::ostringstream md;
  md << "## Which setting when\n\nEach line is the cheapest choice the study measured that "
        "stays within the stated error, from the numbers above (the time as measured in this "
        "run; a candidate is a choice and, for images, a mesh resolution).\n\n"
        "| use | measured on | within | cheapest |\n|---|---|---|---|\n";
  // Images: a (choice, faces) within `limit` of `metric` in every one of `studies`, its time
  // the sum of their frame times.
  auto images = [&](const std::vector<std::string>& studies, const std::string& metric,
                    double limit) {
    std::map<std::pair<std::string, double>, std::array<double, 3>> v;  // ms, worst, count
    for (const StudyRow& r : rows)
      if (std::find(studies.begin(), studies.end(), r.study) != studies.end() &&
          r.metric == metric && r.choice.rfind("peer:", 0) != 0) {
        auto& x = v[{r.choice, r.resolution}];
        x[0] += r.ms;
        x[1] = std::max(x[1], r.value);
        x[2] += 1;
      }
    std::vector<Candidate> c;
    for (const auto& [k, x] : v)
      if (x[2] == double(studies.size()))
        c.push_back({k.first + " at " + fmt(k.second, 7) + " faces", x[0], x[1]});
    return cheapest(c, limit, "/255");
  };
  // Normals: a choice within `limit` of `metric` on every one of `subjects` at its finest
  // resolution, its time the sum.
  auto normals = [&](const std::vector<std::string>& subjects, const std::string& metric,
                     double limit, const std::string& only = "") {
    std::map<std::string, double> finest;
    for (const StudyRow& r : rows)
      if (r.study == "normals") finest[r.subject] = std::max(finest[r.subject], r.resolution);
    std::map<std::string, std::array<double, 3>> v;
    for (const StudyRow& r : rows)
      if (r.study == "normals" && r.metric == metric && r.resolution == finest[r.subject] &&
          std::find(subjects.begin(), subjects.end(), r.subject) != subjects.end() &&
          (only.empty() || r.choice.find(only) != std::string::npos)) {
        auto& x = v[r.choice];
        x[0] += r.ms;
        x[1] = std::max(x[1], r.value);
        x[2] += 1;
      }
    std::vector<Candidate> c;
    for (const auto& [k, x] : v)
      if (x[2] == double(subjects.size())) c.push_back({k, x[0], x[1]});
    return cheapest(c, limit, "°");
  };
  auto faces = [&](const std::vector<std::string>& cases, double limit) {
    std::map<std::string, std::array<double, 3>> v;
    for (const StudyRow& r : rows)
      if (r.study == "robustness" &&
          std::find(cases.begin(), cases.end(), r.subject) != cases.end()) {
        auto& x = v[r.choice];
        x[0] = std::max(x[0], r.ms);  // the slowest case: a mesh may be all of them
        x[1] = std::isnan(r.value) || std::isnan(x[1]) ? std::nan("") : std::max(x[1], r.value);
        x[2] += 1;
      }
    std::vector<Candidate> c;
    for (const auto& [k, x] : v)
      if (x[2] == double(cases.size())) c.push_back({k, x[0], x[1]});
    return cheapest(c, limit, "°") + " per million faces";
  };
  const std::string all_scenes = "every image scene (tight highlight, spotlight edge, near light)";
  md << "| quick preview | " << all_scenes << ", frame ms summed | mean ≤ 4/255 | "
     << images({"image tight highlight", "image spotlight edge", "image near light"}, "mean_err", 4)
     << " |\n";
  md << "| final image | " << all_scenes << " | mean ≤ 1/255 | "
     << images({"image tight highlight", "image spotlight edge", "image near light"}, "mean_err", 1)
     << " |\n";
  md << "| tight highlights | tight highlight (shininess 200) | p99 ≤ 1/255 | "
     << images({"image tight highlight"}, "p99_err", 1) << " |\n";
  md << "| smooth organic scans | vertex normals, the irregular sphere, ellipsoid, torus and "
        "uv-sphere at their finest, ms summed | 95th percentile ≤ 0.5° | "
     << normals({"sphere irregular", "ellipsoid irregular", "torus irregular",
                 "uvsphere irregular"},
                "p95_deg", 0.5)
     << " |\n";
  md << "| CAD-like flat parts (creases kept) | vertex normals with crease 60, the same four "
        "surfaces (smooth: no edge is a crease, so this measures the crease's cost, not flat "
        "faces; a planar face's own normal is exact by construction and not measured here) | "
        "95th percentile ≤ 0.5° | "
     << normals({"sphere irregular", "ellipsoid irregular", "torus irregular",
                 "uvsphere irregular"},
                "p95_deg", 0.5, "crease")
     << " |\n";
  md << "| far from the origin, huge or tiny coordinates | face normals: the needle at 1e6, "
        "the quad at 1e30, 1e-30, 1e200, 1e-200, the slowest case's time | ≤ 0.5° in every case "
        "| "
     << faces({"needle 1e-6 wide at 1e6 from the origin", "non-planar quad at 1e+30",
               "non-planar quad at 1e-30", "non-planar quad at 1e+200",
               "non-planar quad at 1e-200"},
              0.5)
     << " |\n";
  md << "| slivers from triangulation (near the origin) | face normals: the cap triangle, the "
        "near-collinear quad, the ordinary triangle | ≤ 1e-6° in every case | "
     << faces({"cap triangle 1e-7 high", "near-collinear quad (corner 1e-9 off)",
               "ordinary triangle"},
              1e-6)
     << " |\n\n";
  md << "The CSV names each choice in columns: `shading`, `highlight` (blinn or phong), `face`, "
        "`weighting`, `precision`, `crease` (off or the angle), `samples`, `implementation` "
        "(meshlit, a peer, or naive); a blank cell is a part that does not apply (no shading "
        "in the normals study, no vertex weighting for flat shading).\n";
  return md.str();
}

}  // namespace

std::string study_report(const std::vector<StudyRow>& rows, const std::string& command,
                         double total_s, const std::string& figures) {
  // The report: tables straight from the rows, and the sentences from the same numbers.
  std::ostringstream md;
  md << "# What accuracy costs in time\n\nGenerated by `" << command << "` in " << fmt(total_s, 3)
     << " s on this machine; every number below is in `" << figures << "/study.csv`.\n\n";
  // Normals: per surface, at the finest resolution, each choice's mean error and time.
  md << "## Vertex normals against the analytic normals\n\nFinest resolution of each surface; "
        "mean / max angle "
        "in degrees, time in ms (median).\n\n";
  std::map<std::string, double> finest;
  std::map<std::string, int> wins;
  for (const StudyRow& r : rows)
    if (r.study == "normals") finest[r.subject] = std::max(finest[r.subject], r.resolution);
  for (const auto& [subject, faces] : finest) {
    md << "### " << subject << " (" << fmt(faces, 7)
       << " faces)\n\n| choice | mean ° | max ° | ms |\n|---|---|---|---|\n";
    std::map<std::string, std::array<double, 3>> t;
    for (const StudyRow& r : rows)
      if (r.study == "normals" && r.subject == subject && r.resolution == faces) {
        if (r.metric == "mean_deg") t[r.choice][0] = r.value;
        if (r.metric == "max_deg") t[r.choice][1] = r.value;
        t[r.choice][2] = r.ms;
      }
    std::string best;
    double best_err = 1e300;
    for (const auto& [c, v] : t) {
      md << "| " << c << " | " << fmt(v[0]) << " | " << fmt(v[1]) << " | " << fmt(v[2]) << " |\n";
      if (v[0] < best_err && c.rfind("peer:", 0) != 0) best_err = v[0], best = c;
    }
    md << "\nMost exact here: **" << best << "** (" << fmt(best_err) << "°).\n\n";
    ++wins[best.substr(best.find('+') + 1,
                       best.find('+', best.find('+') + 1) - best.find('+') - 1)];
  }
  {
    const std::string subject = "torus irregular";
    std::map<std::string, double> ms;
    for (const StudyRow& r : rows)
      if (r.study == "normals" && r.subject == subject && r.resolution == finest[subject] &&
          r.metric == "mean_deg")
        ms[r.choice] = r.ms;
    const double om = ms["peer:OpenMesh update_normals"], vtk = ms["peer:vtkPolyDataNormals"];
    if (om > 0 && vtk > 0)
      md << "On the " << subject << " (" << fmt(finest[subject], 7)
         << " faces), newell+uniform+double took " << fmt(ms["newell+uniform+double"] / om)
         << "x the time of OpenMesh's update_normals and " << fmt(ms["newell+uniform+double"] / vtk)
         << "x vtkPolyDataNormals'; angle weights " << fmt(ms["newell+angle+double"] / om)
         << "x and Max's " << fmt(ms["newell+max+double"] / om) << "x update_normals'.\n\n";
  }
  md << "Across the " << finest.size() << " surfaces the most exact weighting was: ";
  for (const auto& [w, n] : wins) md << w << " " << n << " time" << (n > 1 ? "s" : "") << "; ";
  md << "no one weighting wins everywhere, as Jin, Lewis and West (\"A Comparison of "
        "Algorithms for Vertex "
        "Normal Computation\", The Visual Computer, 2005) found: the most accurate depends on "
        "the class of "
        "model. Float accumulation matches double to the digits shown except where the error "
        "itself is tiny "
        "(Max's weights on regular spheres), and the face method matters only for polygons "
        "(these are "
        "triangles: Newell and the cross product agree).\n\n";
  md << "![error against time](" << figures + "/pareto-normals.png"
     << ")\n\n";
  md << "## Images against the exact per-pixel reference\n\nA sphere of radius 1 (icospheres "
        "of growing "
        "level) against the exact image of the analytic sphere (ray-traced in double, the same "
        "equation): "
        "mean and 99th-percentile channel error in 8-bit units over pixels fully inside the "
        "silhouette; "
        "frame time in ms.\n\n";
  for (const ImageScene& is : kStudyScenes) {
    const std::string study = std::string("image ") + is.name;
    md << "### " << is.name
       << "\n\n| choice | faces | mean | p99 | frame ms |\n|---|---|---|---|---|\n";
    std::map<std::pair<std::string, double>, std::array<double, 3>> t;
    for (const StudyRow& r : rows)
      if (r.study == study) {
        auto& v = t[{r.choice, r.resolution}];
        if (r.metric == "mean_err" || r.metric == "frame") v[0] = r.value, v[2] = r.ms;
        if (r.metric == "p99_err") v[1] = r.value;
      }
    for (const auto& [k, v] : t)
      md << "| " << k.first << " | " << fmt(k.second, 7) << " | "
         << (k.first.rfind("peer:", 0) == 0 ? "-" : fmt(v[0])) << " | "  // peers: timed only
         << (k.first.rfind("peer:", 0) == 0 ? "-" : fmt(v[1])) << " | " << fmt(v[2]) << " |\n";
    md << "\n";
  }
  // Where Gouraud is worst, and how it falls with resolution.
  std::map<std::string, std::map<double, double>> gouraud, flat;
  for (const StudyRow& r : rows) {
    if (r.metric != "mean_err") continue;
    if (r.choice == "gouraud") gouraud[r.study][r.resolution] = r.value;
    if (r.choice == "flat") flat[r.study][r.resolution] = r.value;
  }
  std::string worst;
  double worst_err = -1;
  for (const auto& [study, by_res] : gouraud)
    if (!by_res.empty() && by_res.begin()->second > worst_err)
      worst_err = by_res.begin()->second, worst = study;
  // The sentences come from the same numbers as the tables.
  std::map<std::string, std::map<double, std::array<double, 2>>> by;  // study -> faces -> mean, p99
  std::map<std::string, std::map<std::string, std::map<double, std::array<double, 2>>>> all;
  for (const StudyRow& r : rows) {
    if (r.study.rfind("image ", 0) != 0) continue;
    auto& v = all[r.study][r.choice][r.resolution];
    if (r.metric == "mean_err") v[0] = r.value;
    if (r.metric == "p99_err") v[1] = r.value;
  }
  md << "**In plain words.** ";
  md << "Gouraud's mean error is worst in *" << worst.substr(6) << "* (" << fmt(worst_err)
     << "/255 at the coarsest mesh) and falls to " << fmt(gouraud[worst].rbegin()->second)
     << "/255 at " << fmt(gouraud[worst].rbegin()->first, 7) << " faces. ";
  for (const auto& [study, choices] : all) {
    const auto& g = choices.at("gouraud");
    const auto& f = choices.at("flat");
    const auto& ph = choices.at("phong");
    md << "In *" << study.substr(6) << "*: Phong goes from " << fmt(ph.begin()->second[0]) << " to "
       << fmt(ph.rbegin()->second[0]) << "/255 (p99 " << fmt(ph.begin()->second[1]) << " to "
       << fmt(ph.rbegin()->second[1]) << "), Gouraud from " << fmt(g.begin()->second[0]) << " to "
       << fmt(g.rbegin()->second[0]) << " (p99 " << fmt(g.begin()->second[1]) << " to "
       << fmt(g.rbegin()->second[1]) << "), flat from " << fmt(f.begin()->second[0]) << " to "
       << fmt(f.rbegin()->second[0]) << " (p99 " << fmt(f.begin()->second[1]) << " to "
       << fmt(f.rbegin()->second[1]) << ")";
    double flat_ok = -1;
    for (const auto& [faces, v] : f)
      if (v[0] < 2 && flat_ok < 0) flat_ok = faces;
    if (flat_ok > 0) md << "; flat's mean is under 2/255 from " << fmt(flat_ok, 7) << " faces";
    for (const auto& [faces, v] : f)
      if (g.count(faces) && v[1] < g.at(faces)[1]) {
        md << "; at " << fmt(faces, 7) << " faces flat's p99 (" << fmt(v[1])
           << ") is below Gouraud's (" << fmt(g.at(faces)[1]) << ")";
        break;
      }
    md << ". ";
  }
  // Ratios against the peers, at the finest mesh of the first scene.
  {
    const std::string first = "image " + std::string(kStudyScenes[0].name);
    double finest_faces = 0;
    for (const StudyRow& r : rows)
      if (r.study == first) finest_faces = std::max(finest_faces, r.resolution);
    std::map<std::string, double> frame, build;
    for (const StudyRow& r : rows)
      if (r.study == first && r.resolution == finest_faces) {
        if (r.metric == "mean_err" || r.metric == "frame") frame[r.choice] = r.ms;
        if (r.metric == "shader_build") build[r.choice] = r.value;
      }
    const double stock = frame["peer:VTK stock mapper (gouraud)"];
    if (stock > 0) {
      md << "At " << fmt(finest_faces, 7) << " faces (" << kStudyScenes[0].name
         << ") a frame costs, against VTK's stock mapper: ";
      for (const char* c : {"flat", "gouraud", "phong"})
        md << c << " " << fmt(frame[c] / stock) << "x; ";
      md << "the shader builds took " << fmt(build["flat"]) << ", " << fmt(build["gouraud"])
         << " and " << fmt(build["phong"]) << " ms. ";
    }
  }
  md << "So flat shading is good enough once the faces are small against the change of the "
        "light, and "
        "Gouraud's largest errors stay where the light changes within a face (a highlight, a "
        "spot's edge), "
        "which only per-fragment lighting follows.\n\n";
  md << "![error against time](" << figures + "/pareto-images.png"
     << ")\n\nHeat maps (blue 0, red 16/255 or more) of flat and Gouraud against the exact "
        "image, middle resolution: ";
  for (const ImageScene& is : kStudyScenes) {
    std::string file = is.name;
    std::replace(file.begin(), file.end(), ' ', '-');
    for (const char* m : {"flat", "gouraud"})
      md << "![" << is.name << " " << m << "](" << figures + "/heat-" + file + "-" + m + ".png"
         << ") ";
  }
  md << "\n\n## Multisampling\n\nSilhouette pixels of a white emissive sphere against the "
        "exact coverage "
        "(8 x 8 subsamples per pixel): mean error in 8-bit units, frame time in ms.\n\n| "
        "samples | mean | frame ms |\n|---|---|---|\n";
  std::vector<const StudyRow*> ms;
  for (const StudyRow& r : rows)
    if (r.study == "multisampling") {
      md << "| " << r.choice << " | " << fmt(r.value) << " | " << fmt(r.ms) << " |\n";
      ms.push_back(&r);
    }
  if (ms.size() >= 2)
    md << "\n"
       << ms.back()->choice << " take the silhouette error from " << fmt(ms.front()->value)
       << " to " << fmt(ms.back()->value) << "/255 for " << fmt(ms.back()->ms / ms.front()->ms)
       << "x the frame time; "
       << "meshlit's default stays 0 samples (the images the tests compare are aliased "
          "alike).\n";
  md << "\n";
  md << robustness_section(rows) << which_setting_when(rows);
  return md.str();
}

}  // namespace meshlit
