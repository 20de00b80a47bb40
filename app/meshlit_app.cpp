// meshlit: the desktop mesh-inspection app (Qt 5 Widgets, a real X window).
//   meshlit [MESH|SCENE]
//   meshlit --screenshot OUT.png [--size WxH] [camera flags] [MESH|SCENE]   renders the first
//   frame, saves, exits

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <optional>
#include <cstdlib>
#include <string>

#include <QVTKOpenGLNativeWidget.h>
#include <QApplication>
#include <QSurfaceFormat>

#include "app/main_window.hpp"
#include "app/tool_main.hpp"
#include "lighting/camera.hpp"
#include "lighting/overlays.hpp"
#include "meshio/diagnostics.hpp"
#include "meshio/errors.hpp"

int main(int argc, char** argv) {
  std::string path, screenshot, window_image, show, background_text, diagnostic;
  std::optional<double> glyph_scale;
  int width = 0, height = 0, samples = 0;
  bool orient = false, use_mtl = false;
  meshlit::CameraFlags camera_flags;
  // A number flag: the whole word must be a finite number.
  auto number = [](const char* flag, const char* text, std::optional<double>& out) {
    char* end = nullptr;
    const double v = std::strtod(text, &end);
    if (end == text || *end != '\0' || !std::isfinite(v) || std::isspace((unsigned char)*text)) {
      std::fprintf(stderr, "meshlit: %s: expected a number, got '%s'\n", flag, text);
      return false;
    }
    out = v;
    return true;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf(
          "meshlit [MESH|SCENE]: inspect a mesh under the light and material model of "
          "docs/scene-format.md.\n"
          "  --screenshot OUT.png   open the window, render the first frame, save it as OUT.png, "
          "exit\n"
          "  --grab-window OUT.png  the same with the whole window, panels and all\n"
          "  --size WxH             the view's size in pixels\n"
          "  --diagnostic KIND      select the Diagnostics row KIND (\"boundary loops\", ...): its\n"
          "                         first instance is framed and highlighted (docs/inspection.md)\n"
          "  --show LIST            overlays, comma-separated: wireframe, vertex-normals, "
          "face-normals,\n"
          "                         lights, suspects (degenerate faces, Newell/cross over 5 "
          "degrees apart),\n"
          "                         boundary, non-manifold, flipped, components "
          "(docs/inspection.md)\n"
          "  --glyph-scale F        normal glyphs' length, a fraction of the diagonal "
          "(default 0.03)\n"
          "  --background R,G,B     each in [0, 1]: over the scene's background\n"
          "  --up AXIS              +X, -X, +Y, -Y, +Z, -Z or x,y,z: the scene's camera.view_up\n"
          "  --view NAME            front, back, left, right, top, bottom, iso (camera.view)\n"
          "  --azimuth DEG, --elevation DEG, --zoom F   over camera.azimuth, .elevation, .zoom\n"
          "The scene format: docs/scene-format.md.\n"
          "  --orient               make each component's winding coherent (the panel's "
          "\"orient faces\")\n"
          "  --mtl                  an OBJ's material library (mtllib) fills the material under\n"
          "                         the scene's \"material\" (off: the format's defaults)\n"
          "  --samples N            anti-aliasing: 0 (off, the default) or 4 samples\n"
          "Keys: Help > Keys (F1) lists every one (docs/app.md); mouse: trackball camera.\n"
          "Exit codes: 0 ok, 2 usage, 3 bad input, 4 rendering failed, 1 the screenshot cannot be\n"
          "written.\n");
      return meshlit::kExitOk;
    } else if (a == "--orient") {
      orient = true;
    } else if (a == "--mtl") {
      use_mtl = true;
    } else if (a == "--samples" && i + 1 < argc) {
      const std::string n = argv[++i];
      if (n != "0" && n != "4") {
        std::fprintf(stderr, "meshlit: --samples: expected 0 or 4, got '%s'\n", n.c_str());
        return meshlit::kExitUsage;
      }
      samples = n == "4" ? 4 : 0;
    } else if (a == "--grab-window" && i + 1 < argc) {
      window_image = argv[++i];
    } else if (a == "--diagnostic" && i + 1 < argc) {
      diagnostic = argv[++i];
    } else if (a == "--screenshot" && i + 1 < argc) {
      screenshot = argv[++i];
    } else if (a == "--up" && i + 1 < argc) {
      camera_flags.up = argv[++i];
    } else if (a == "--view" && i + 1 < argc) {
      camera_flags.view = argv[++i];
    } else if (a == "--azimuth" && i + 1 < argc) {
      if (!number("--azimuth", argv[++i], camera_flags.azimuth)) return meshlit::kExitUsage;
    } else if (a == "--elevation" && i + 1 < argc) {
      if (!number("--elevation", argv[++i], camera_flags.elevation)) return meshlit::kExitUsage;
    } else if (a == "--zoom" && i + 1 < argc) {
      if (!number("--zoom", argv[++i], camera_flags.zoom)) return meshlit::kExitUsage;
    } else if (a == "--show" && i + 1 < argc) {
      show = argv[++i];
    } else if (a == "--background" && i + 1 < argc) {
      background_text = argv[++i];
    } else if (a == "--glyph-scale" && i + 1 < argc) {
      if (!number("--glyph-scale", argv[++i], glyph_scale)) return meshlit::kExitUsage;
      if (!(*glyph_scale > 0)) {
        std::fprintf(stderr, "meshlit: --glyph-scale: expected a number > 0, got '%s'\n", argv[i]);
        return meshlit::kExitUsage;
      }
    } else if (a == "--size" && i + 1 < argc) {
      if (!meshlit::parse_size(argv[++i], width, height)) {
        std::fprintf(stderr, "meshlit: --size: expected WxH with each 1..16384, got '%s'\n",
                     argv[i]);
        return meshlit::kExitUsage;
      }
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "meshlit: unknown option %s (see --help)\n", a.c_str());
      return meshlit::kExitUsage;
    } else if (path.empty()) {
      path = a;
    } else {
      std::fprintf(stderr, "meshlit: one MESH or SCENE at most (see --help)\n");
      return meshlit::kExitUsage;
    }
  }
  meshlit::OverlayFlags f;
  if (const std::string bad = meshlit::parse_overlay_list(show, f); !bad.empty()) {
    std::fprintf(stderr, "meshlit: %s\n", bad.c_str());
    return meshlit::kExitUsage;
  }
  if (glyph_scale) f.glyph_scale = *glyph_scale;
  std::optional<meshlit::Rgb> background;
  if (!background_text.empty()) {
    meshlit::Rgb c;
    if (const std::string bad = meshlit::parse_background(background_text, c); !bad.empty()) {
      std::fprintf(stderr, "meshlit: %s\n", bad.c_str());
      return meshlit::kExitUsage;
    }
    background = c;
  }
  if (!diagnostic.empty()) {
    const auto& kinds = meshlit::diagnostic_kinds();
    if (std::find(kinds.begin(), kinds.end(), diagnostic) == kinds.end()) {
      std::string list;
      for (const std::string& k : kinds) list += (list.empty() ? "'" : ", '") + k + "'";
      std::fprintf(stderr, "meshlit: --diagnostic: no kind '%s' (the kinds: %s)\n",
                   diagnostic.c_str(), list.c_str());
      return meshlit::kExitUsage;
    }
    if (path.empty()) {
      std::fprintf(stderr, "meshlit: --diagnostic needs a MESH or SCENE to look at\n");
      return meshlit::kExitUsage;
    }
  }
  {
    meshlit::Camera check;
    if (const std::string bad = meshlit::apply_camera_flags(camera_flags, check); !bad.empty()) {
      std::fprintf(stderr, "meshlit: %s\n", bad.c_str());
      return meshlit::kExitUsage;
    }
  }
  // Qt aborts without a display; say so instead.
  const char* display = std::getenv("DISPLAY");
  const char* platform = std::getenv("QT_QPA_PLATFORM");
  if ((!display || !*display) && (!platform || !*platform)) {
    std::fprintf(stderr,
                 "meshlit: no X display (DISPLAY is not set); meshlit-shot renders without one\n");
    return meshlit::kExitRenderFailed;
  }
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  meshlit::MainWindow window;
  window.overlay_flags() = f;
  window.set_background(background);
  window.set_camera_flags(camera_flags);
  window.set_orient(orient);
  window.set_use_mtl(use_mtl);
  if (samples) window.set_multisamples(samples);
  if (width > 0) window.view_widget()->setFixedSize(width, height);
  window.resize(1100, 750);
  window.show();
  app.processEvents();

  const bool batch = !screenshot.empty() || !window_image.empty();
  if (!path.empty()) {
    const std::string error = window.open_path(path, batch);
    if (!error.empty() && batch) {
      std::fprintf(stderr, "meshlit: %s\n", error.c_str());
      return meshlit::kExitBadInput;
    }
  }
  if (!diagnostic.empty()) window.wait_for_diagnostics();
  if (!diagnostic.empty() && !window.select_diagnostic(diagnostic)) {
    std::fprintf(stderr, "meshlit: --diagnostic: the faults of %s could not be looked for\n",
                 path.c_str());
    return meshlit::kExitUsage;
  }
  if (!window_image.empty()) {
    app.processEvents();
    std::string error;
    if (!window.save_window_image(window_image, &error)) {
      std::fprintf(stderr, "meshlit: %s\n", error.c_str());
      return meshlit::kExitOther;
    }
    if (screenshot.empty()) return meshlit::kExitOk;
  }
  if (!screenshot.empty()) {
    app.processEvents();
    window.render();
    // No message box here: it would wait for a click that never comes.
    std::string error;
    if (window.save_screenshot(screenshot, 0, 0, &error)) return meshlit::kExitOk;
    std::fprintf(stderr, "meshlit: %s\n", error.c_str());
    return meshlit::kExitOther;
  }
  return app.exec();
}
