// meshlit-bench: timings of meshlit against its peers, measured in one run.

#include "app/bench.hpp"
#include "app/tool_main.hpp"

using namespace meshlit;

int main(int argc, char** argv) {
  CLI::App app{
      "Times meshlit against its peers in the same run and prints the ratios.\n"
      "  normals: face method x weighting x precision x creases on a torus with exact\n"
      "           normals, beside OpenMesh update_normals, vtkPolyDataNormals, a flat\n"
      "           float loop and memcpy.\n"
      "  load:    binary PLY and OBJ into the mesh, beside OpenMesh and VTK readers.\n"
      "  render:  frame times through OSMesa against VTK's stock mapper.\n"
      "  overlays: an orbit's frame time with wireframe and boundary shown against none.\n"
      "  pipeline: start to PNG as whole processes, meshlit-shot against stock-shot (VTK's\n"
      "           stock pipeline), and each one's stages.\n"
      "  stock-shot PLY OUT.png [--stats]: the stock side of pipeline, alone.\n"
      "  batch:   meshes of mixed formats and sizes to PNGs: a loop of single meshlit-shot\n"
      "           calls against meshlit-shot --batch (and --jobs 2), whole processes.",
      "meshlit-bench"};
  app.require_subcommand(1);
  BenchOptions o;
  for (CLI::App* sub :
       {app.add_subcommand("normals", "normals: error and time"),
        app.add_subcommand("load", "mesh loading time"),
        app.add_subcommand("render", "frame times through OSMesa against VTK's stock mapper"),
        app.add_subcommand("overlays", "orbit frame times with and without overlays"),
        app.add_subcommand("pipeline", "start to PNG as whole processes against VTK's stock "
                                       "pipeline")}) {
    sub->add_option("--faces", o.faces, "triangles in the torus")->capture_default_str();
    sub->add_option("--runs", o.runs, "timed runs (median reported)")->capture_default_str();
    sub->add_flag("--json", o.json, "one JSON object per measurement");
  }
  int batch_runs = 1;
  CLI::App* batch = app.add_subcommand("batch", "a loop of single meshlit-shot calls against --batch");
  batch->add_option("--items", o.items, "meshes in the list (100 to 100k faces)")
      ->check(CLI::Range(2, 100000))
      ->capture_default_str();
  batch->add_option("--size", o.size, "meshlit-shot --size (default: its 800x600)");
  batch->add_option("--runs", batch_runs, "timed runs of each (fastest reported)")->capture_default_str();
  batch->add_option("--dir", o.dir, "folder for the temporary files (/tmp)");
  batch->add_flag("--json", o.json, "one JSON object per measurement");
  app.get_subcommand("normals")->add_flag("--irregular", o.irregular, "jittered torus");
  app.get_subcommand("normals")->add_option(
      "--only", o.only, "only the meshlit cases containing this, e.g. newell+uniform");
  app.get_subcommand("load")->add_option("--dir", o.dir, "folder for the temporary files (/tmp)");
  app.get_subcommand("render")->add_option("--dir", o.dir, "folder for the temporary files (/tmp)");
  app.get_subcommand("pipeline")->add_option("--dir", o.dir, "folder for the temporary files (/tmp)");
  std::string stock_ply, stock_out;
  bool stock_stats = false;
  CLI::App* stock = app.add_subcommand("stock-shot", "VTK's stock pipeline, file to PNG");
  stock->add_option("PLY", stock_ply, "binary or ASCII PLY")->required();
  stock->add_option("OUT", stock_out, "PNG")->required();
  stock->add_flag("--stats", stock_stats, "one JSON line of stage times (ms)");
  for (const char* sub : {"render", "overlays"})
    app.get_subcommand(sub)
        ->add_option("--samples", o.samples, "multisamples, 0..4")
        ->check(CLI::Range(0, 4));
  return tool_main(app, argc, argv, [&] {
    if (app.got_subcommand("normals")) return bench_normals(o);
    if (app.got_subcommand("render")) return bench_render(o);
    if (app.got_subcommand("overlays")) return bench_overlays(o);
    if (app.got_subcommand("pipeline")) return bench_pipeline(o);
    if (app.got_subcommand("stock-shot")) return stock_shot(stock_ply, stock_out, stock_stats);
    if (app.got_subcommand("batch")) {
      o.runs = batch_runs;
      return bench_batch(o);
    }
    return bench_load(o);
  });
}
