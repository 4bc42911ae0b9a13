// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// pvr: the sequential renderer CLI. Loads a mesh (or builds the embedded non-convex default
// scene), renders one frame per view with Koyamada-style cell-to-cell ray casting and writes the
// image. With --json, stdout gets exactly one JSON object per frame (frame, width, height, cells,
// nodes, time_s, samples, segments, lost_rays, steps_per_s, ...); time_s is the render call only,
// not the mesh reading. Several views ("0,0;90,0") give several frames; their images are named
// IMG.<frame>.png.
//
// Exit codes: 0 ok; 2 bad flag or flag value (reason and usage on stderr); 1 bad input (the mesh,
// transfer-function or image file; one line naming the file and the field) or an internal error.
// Exceptions are caught only in main.
#include <unistd.h>

#include <arpa/inet.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <new>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "apps/cli.h"
#include "apps/json.h"
#include "apps/frame_names.h"
#include "apps/heap_pages.h"
#include "apps/pipeline_command.h"
#include "apps/serial_scene.h"
#include "apps/simulate_command.h"
#include "apps/web_server.h"
#include "parallel/mpi_session.h"
#include "renderer/camera.h"
#include "apps/error_report.h"
#include "renderer/generators.h"
#include "renderer/mesh/vtu_writer.h"
#include "renderer/paraview_camera.h"
#include "renderer/image.h"
#include "renderer/output_file.h"
#include "renderer/mesh/cell_order.h"
#include "renderer/mesh/mesh_io.h"
#include "renderer/render.h"
#include "renderer/transfer_function.h"
#include "renderer/traversal.h"
#include "renderer/visibility.h"

namespace {


// Mean of the pixels' error bounds over the pixels with a ray, summed in pixel order (the same
// for any number of threads).
double meanBound(const pvr::RenderResult& result) {
  double sum = 0.0;
  for (float b : result.error_bounds) sum += b;
  return result.stats.rays > 0 ? sum / static_cast<double>(result.stats.rays) : 0.0;
}

cli::Parser makeParser() {
  cli::Parser parser(
      "pvr",
      {"[--mesh PATH [--q QFILE]] [--scalar NAME] [--cell-data constant|to-points] [--tf FILE|PRESET] [--size WxH]",
       "    [--view AZ,EL[,ZOOM]] [--fov DEG] [--camera POS;FOCAL;UP[;ANGLE]|FILE.pvcc]",
       "    [--integrator midpoint|samples:N|exact|adaptive [--tolerance T]] [--ert T] [--out IMG.png|IMG.pfm|IMG.vti]",
       "    [--background black|white|transparent|R,G,B] [--counts IMG.pfm] [--json]",
       "--error-report [--report-csv FILE.csv] [--report-repeats N] [--report-ert T] (same mesh/view/size flags)",
       "--simulate K [--frames F] [--rotate DEG] [--model LIST] [--scheme LIST] [--cells N] [--clusters C]",
       "    [--distribution nca|sca] [--eps E] [--no-true-load] [--dump-hypergraph PATTERN.hgr] (same mesh/view/size flags)",
       "[--frames F] [--rotate DEG]: F views, frame f at azimuth AZ + f*DEG (--out takes a pattern: out/f_%04d.png)",
       "... under mpirun -np K: per frame work load, remap (--model hp1|hp2|jagged [--portfolio]), cluster",
       "    migration and rendering of each rank's region; [--distribution nca|sca] [--scheme S] [--regions PATTERN.png|.vti]",
       "--serve PORT [--bind ADDR]: a browser viewer at http://ADDR:PORT/ (also under mpirun; same mesh/size flags)",
       "--help | --version"});
  parser.addValue("", "mesh", "PATH", "mesh file: .vtk, .vtu, .pvtu, or a PLOT3D grid with --q",
                  "the built-in non-convex scene");
  parser.addValue("", "q", "QFILE", "PLOT3D solution file for a PLOT3D --mesh");
  parser.addValue("", "scalar", "NAME", "point or cell array (or PLOT3D quantity) to render", "the reader's default");
  parser.addValue("", "cell-data", "constant|to-points",
                  "how a cell array is rendered: constant over each cell, or averaged to the points as ParaView's "
                  "Cell Data to Point Data does", "constant");
  parser.addValue("", "tf", "FILE|PRESET",
                  "transfer function: a preset (default, scene, or ParaView's 'Cool to Warm', 'Viridis (matplotlib)', "
                  "Grayscale, Jet), a ParaView colour map file (.json as the Color Map Editor exports it, or .xml), or a "
                  "file of 't r g b sigma' lines", "default with --mesh, scene for the built-in scene");
  parser.addValue("", "range", "MIN,MAX",
                  "the scalar range the transfer function spans, absolute, so that frames and data sets share a "
                  "colour scale (default: the data's range)");
  parser.addValue("", "opacity-unit-distance", "D",
                  "for ParaView colour maps: the thickness (world units) whose opacity the map gives, ParaView's Scalar "
                  "Opacity Unit Distance; sigma = -ln(1 - opacity) / D", "1");
  parser.addValue("", "size", "WxH", "image size in pixels", "800x800");
  parser.addValue("", "view", "AZ,EL[,ZOOM]", "azimuth, elevation in degrees and zoom; ';' separates frames", "0,0,1");
  parser.addValue("", "fov", "DEG", "perspective camera with this vertical field of view in (0, 170); 0 = orthographic", "0");
  parser.addValue("", "camera", "POS;FOCAL;UP[;ANGLE]|FILE.pvcc",
                  "ParaView's camera instead of --view: position, focal point and view-up as x,y,z each, and the vertical "
                  "view angle (default 30), as its Python shell prints them, or a camera file from its Save Camera");
  parser.addValue("", "integrator", "KIND",
                  "midpoint, samples:N, exact, or adaptive (the cheapest of midpoint and exact per segment that keeps "
                  "every pixel within --tolerance)",
                  "midpoint");
  parser.addValue("", "tolerance", "T",
                  "with --integrator adaptive: the bound on every pixel's error, per premultiplied colour channel, in (0, 1]",
                  "1e-4");
  parser.addValue("", "ert", "T", "early ray termination opacity threshold in (0, 1]; 1 = off", "1");
  parser.addValue("", "out", "IMG", "write the image (.png, .pfm, or .vti: VTK image data ParaView opens, RGBA with the arrays intersections and entry_depth); with several frames a pattern with one integer "
                  "field (out/frame_%04d.pfm), else IMG.<frame>.png", "no image");
  parser.addValue("", "background", "black|white|transparent|R,G,B",
                  "what --out's PNG and PFM are written over; transparent: an RGBA PNG whose alpha is the opacity "
                  "(the .vti always keeps the premultiplied RGBA)", "black");
  parser.addValue("", "regions", "PATTERN.png|.vti",
                  "under mpirun or --simulate: write each frame's screen regions, a colour per rank (.vti: also the "
                  "point array rank; --simulate adds _MODEL_SCHEME to the name)");
  parser.addSwitch("", "portfolio", "under mpirun: every rank partitions with its own seed, the lowest TVoC wins");
  parser.addSwitch("", "adapt-speed",
                   "under mpirun, hp1/hp2: split the load by each rank's measured rendering speed (the partition "
                   "then depends on timing; the image does not)");
  parser.addValue("", "share-history", "N",
                  "under mpirun: a rank keeps replicas N remaps after its region stopped needing them, to draw "
                  "other ranks' pixels (more memory, more pixels to share)", "1");
  parser.addSwitch("", "no-sharing",
                   "under mpirun: each rank draws its own region only (by default a rank that finishes early "
                   "draws pixels of other ranks whose clusters it holds too; the image does not change)");
  parser.addSwitch("", "serial-baseline",
                   "under mpirun, for benchmarks: before each frame every rank in turn renders it alone from the "
                   "whole mesh as pvr without mpirun does (one thread), and the JSON gets t_serial (seconds, per "
                   "rank) and serial_same (the images bit for bit): one rank's time measured seconds from the "
                   "pipeline's, on each core");
  parser.addValue("", "write-mesh", "FILE.vtu",
                  "write the mesh as read (the tetrahedra, the scalar) as a .vtu ParaView opens; with --simulate K the "
                  "cells the transfer function can see, with the cell arrays cluster and owner (the rank that reads it)");
  parser.addValue("", "counts", "IMG.pfm", "write the ray-cell intersections per pixel as a grey PFM (cells the transfer function can see)");
  parser.addSwitch("", "json", "print one JSON object per frame on stdout");
  parser.addSwitch("", "error-report",
                   "render the first view with every integrator setting and print time and error against the "
                   "exact-reference image (also as CSV, which pvr-plot-error-report charts)");
  parser.addValue("", "report-csv", "FILE.csv", "where --error-report writes its CSV",
                  "beside --out, else ./error_report.csv");
  parser.addValue("", "report-repeats", "N", "renders per setting in --error-report; the time is their median", "3");
  parser.addValue("", "report-ert", "T", "the early-termination threshold --error-report compares with ert 1", "0.99");
  parser.addValue("", "serve", "PORT",
                  "interactive exploration: serve a viewer page on PORT (0: any free port, printed) where dragging "
                  "rotates, the wheel zooms and the transfer function and integrator can be edited; every view is a "
                  "frame (with its remap under mpirun); --json prints each frame's record");
  parser.addValue("", "bind", "ADDR", "with --serve: the IPv4 address to listen on (0.0.0.0: every interface)",
                  "127.0.0.1");
  simulate_command::addFlags(parser);
  parser.addSwitch("h", "help", "print this help and exit");
  parser.addSwitch("", "version", "print the version and exit");
  return parser;
}

struct Settings {
  std::optional<pvr::MeshSource> mesh;
  std::string tf = "default";
  double opacity_unit_distance = 1.0;
  std::optional<pvr::ValueRange> range;
  int width = 800, height = 800;
  std::vector<pvr::ViewAngles> views;
  pvr::IntegratorSpec integrator;
  double ert = 1.0;
  std::optional<std::string> out;
  pvr::Background background;
  std::optional<std::string> regions;
  std::optional<std::string> counts;
  bool json = false;
  bool error_report = false;
  std::filesystem::path report_csv = "error_report.csv";
  int report_repeats = 3;
  double report_ert = 0.99;
  std::optional<int> serve_port;  // --serve
  std::string serve_bind = "127.0.0.1";
};

double parseNumber(const std::string& text, const std::string& flag) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value))
    throw cli::UsageError(flag + ": not a number: '" + text + "'");
  return value;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, sep)) parts.push_back(part);
  if (!text.empty() && text.back() == sep) parts.push_back("");
  return parts;
}

// A frame needs some 64 bytes per pixel on each rank (the image, the pixel mask and entry table,
// the load image with its difference arrays, the pixel-to-rank maps; rank 0 also the gathered
// image). Refuse a size the machine cannot hold, with the reason, instead of dying in the allocator
// or in the kernel's out-of-memory killer halfway through a run.
void checkFrameMemory(int width, int height, int ranks) {
  const double need = 64.0 * width * height * ranks;
  const double have = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  if (have > 0.0 && need > 0.8 * have) {
    char text[256];
    std::snprintf(text, sizeof text, "--size %dx%d: %d rank(s) need about %.1f GiB for a frame, more than 80%% of this machine's %.1f GiB",
                  width, height, ranks, need / (1 << 30), have / (1 << 30));
    throw cli::UsageError(text);
  }
}

Settings settingsFrom(const cli::Args& args) {
  Settings s;
  if (!args.positional().empty()) throw cli::UsageError("unexpected argument '" + args.positional()[0] + "'");
  if (args.has("mesh")) {
    s.mesh = pvr::MeshSource{args.string("mesh", ""), args.string("q", ""), args.string("scalar", "")};
    const std::string cell_data = args.string("cell-data", "constant");
    const std::optional<pvr::CellData> mode = pvr::parseCellData(cell_data);
    if (!mode) throw cli::UsageError("--cell-data: expected constant or to-points, got '" + cell_data + "'");
    s.mesh->cell_data = *mode;
  } else if (args.has("q") || args.has("scalar") || args.has("cell-data")) {
    throw cli::UsageError(std::string(args.has("q") ? "--q" : args.has("scalar") ? "--scalar" : "--cell-data") +
                          " needs --mesh (the built-in scene has one scalar)");
  }
  // The built-in scene is one unit across: it gets the denser "scene" ramp unless told otherwise.
  s.tf = args.string("tf", pvr::defaultTransferName(s.mesh.has_value()));
  if (args.has("range")) {
    const std::string text = args.string("range", "");
    const size_t comma = text.find(',');
    if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos)
      throw cli::UsageError("--range: expected MIN,MAX, got '" + text + "'");
    const double lo = parseNumber(text.substr(0, comma), "--range"), hi = parseNumber(text.substr(comma + 1), "--range");
    if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi))
      throw cli::UsageError("--range: MIN must be below MAX, both finite, got '" + text + "'");
    s.range = pvr::ValueRange{lo, hi};
  }
  s.opacity_unit_distance = args.real("opacity-unit-distance", 1.0);
  if (!(s.opacity_unit_distance > 0.0 && s.opacity_unit_distance < 1e30))
    throw cli::UsageError("--opacity-unit-distance: D must be a positive number");
  const std::string size = args.string("size", "800x800");
  const auto wh = split(size, 'x');
  if (wh.size() != 2) throw cli::UsageError("--size: expected WxH, got '" + size + "'");
  const double w = parseNumber(wh[0], "--size"), h = parseNumber(wh[1], "--size");
  if (w < 1 || h < 1 || w > 32768 || h > 32768 || w != std::floor(w) || h != std::floor(h)) {
    throw cli::UsageError("--size: W and H must be integers in [1, 32768], got '" + size + "'");
  }
  s.width = static_cast<int>(w);
  s.height = static_cast<int>(h);
  for (const std::string& view : split(args.string("view", "0,0"), ';')) {
    const auto parts = split(view, ',');
    if (parts.size() < 2 || parts.size() > 3)
      throw cli::UsageError("--view: expected AZ,EL[,ZOOM], got '" + view + "'");
    pvr::ViewAngles angles{parseNumber(parts[0], "--view"), parseNumber(parts[1], "--view"), 1.0};
    if (parts.size() == 3) angles.zoom = parseNumber(parts[2], "--view");
    if (!(angles.zoom > 0.0)) throw cli::UsageError("--view: ZOOM must be > 0, got '" + parts[2] + "'");
    s.views.push_back(angles);
  }
  const double fov = args.real("fov", 0.0);
  if (!(fov == 0.0 || (fov > 0.0 && fov < 170.0)))
    throw cli::UsageError("--fov: DEG must be in (0, 170), or 0 for orthographic, got " + *args.value("fov"));
  for (pvr::ViewAngles& v : s.views) v.fov = fov;
  if (args.has("camera")) {
    if (args.has("view") || args.has("fov")) throw cli::UsageError("--camera replaces --view and --fov: give one of them");
    if (args.has("simulate") || args.has("frames") || args.has("rotate") || args.has("path"))
      throw cli::UsageError("--camera is one fixed view; --simulate, --frames, --rotate and --path turn the --view angles");
    const std::string camera = args.string("camera", "");
    try {
      s.views = {pvr::ViewAngles{.look_at = pvr::cameraFromUser(camera)}};
    } catch (const pvr::CameraError& e) {
      throw cli::UsageError(e.what());
    }
  }
  if (!args.has("simulate") && (args.has("frames") || args.has("rotate") || args.has("path"))) {
    // The view path from the first view, as --simulate and mpirun run it (renderer/view_path.h).
    if (s.views.size() != 1) throw cli::UsageError("--frames/--rotate/--path: give one --view to start from");
    const std::int64_t frames = args.integer("frames", 12);
    if (frames < 1 || frames > 100000) throw cli::UsageError("--frames: F must be in [1, 100000]");
    const double step = args.real("rotate", 30.0);
    try {
      s.views = pvr::viewSequence(simulate_command::viewPathFlag(args), s.views.front(), static_cast<int>(frames), step);
    } catch (const std::invalid_argument& e) {
      throw cli::UsageError(std::string("--path: ") + e.what());
    }
  }
  try {
    s.integrator = pvr::IntegratorSpec::parse(args.string("integrator", "midpoint"));
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(std::string("--integrator: ") + e.what());
  }
  if (args.has("tolerance")) {
    if (s.integrator.kind != pvr::IntegratorSpec::Kind::kAdaptive)
      throw cli::UsageError("--tolerance needs --integrator adaptive");
    s.integrator.tolerance = args.real("tolerance", pvr::IntegratorSpec::kDefaultTolerance);
    if (!(s.integrator.tolerance > 0.0 && s.integrator.tolerance <= 1.0))
      throw cli::UsageError("--tolerance: T must be in (0, 1], got " + *args.value("tolerance"));
  }
  s.ert = args.real("ert", 1.0);
  if (!(s.ert > 0.0 && s.ert <= 1.0)) throw cli::UsageError("--ert: T must be in (0, 1], got " + *args.value("ert"));
  if (args.has("out")) {
    s.out = args.string("out", "");
    const std::string ext = pvr::imageExtension(*s.out);
    if (ext != ".png" && ext != ".pfm" && ext != ".vti")
      throw cli::UsageError("--out: expected a .png, .pfm or .vti name, got '" + *s.out + "'");
    frame_names::checkPattern(*s.out, "--out");
  }
  if (args.has("background")) {
    const std::string text = args.string("background", "");
    const std::optional<pvr::Background> background = pvr::parseBackground(text);
    if (!background) throw cli::UsageError("--background: expected black, white, transparent or R,G,B in [0, 1], got '" + text + "'");
    if (!s.out) throw cli::UsageError("--background needs --out");
    s.background = *background;
  }
  if (args.has("regions")) {
    s.regions = args.string("regions", "");
    if (pvr::imageExtension(*s.regions) != ".png" && pvr::imageExtension(*s.regions) != ".vti")
      throw cli::UsageError("--regions: expected a .png or .vti name or pattern, got '" + *s.regions + "'");
    frame_names::checkPattern(*s.regions, "--regions");
  }
  if (args.has("counts")) {
    s.counts = args.string("counts", "");
    if (std::filesystem::path(*s.counts).extension() != ".pfm")
      throw cli::UsageError("--counts: expected a .pfm name, got '" + *s.counts + "'");
  }
  s.json = args.has("json");
  s.error_report = args.has("error-report");
  if (!s.error_report && (args.has("report-csv") || args.has("report-repeats") || args.has("report-ert")))
    throw cli::UsageError("--report-csv, --report-repeats and --report-ert need --error-report");
  if (args.has("report-csv")) {
    s.report_csv = args.string("report-csv", "");
    if (s.report_csv.extension() != ".csv")
      throw cli::UsageError("--report-csv: expected a .csv name, got '" + s.report_csv.string() + "'");
  } else if (s.out) {
    s.report_csv = std::filesystem::path(*s.out).parent_path() / "error_report.csv";
  }
  const std::int64_t repeats = args.integer("report-repeats", 3);
  if (repeats < 1 || repeats > 100) throw cli::UsageError("--report-repeats: N must be in [1, 100]");
  s.report_repeats = static_cast<int>(repeats);
  s.report_ert = args.real("report-ert", 0.99);
  if (!(s.report_ert > 0.0 && s.report_ert < 1.0)) throw cli::UsageError("--report-ert: T must be in (0, 1)");
  if (s.error_report && s.views.size() > 1) std::cerr << "pvr: warning: --error-report renders the first view only\n";
  if (args.has("serve")) {
    const std::int64_t port = args.integer("serve", 0);
    if (port < 0 || port > 65535) throw cli::UsageError("--serve: PORT must be in [0, 65535], got " + *args.value("serve"));
    for (const char* flag : {"out", "regions", "counts", "frames", "rotate", "path", "camera", "simulate", "error-report",
                             "write-mesh", "serial-baseline"})
      if (args.has(flag))
        throw cli::UsageError(std::string("--serve: --") + flag + " does not apply, the viewer asks for the frames");
    if (s.views.size() != 1) throw cli::UsageError("--serve: give one --view to start from");
    s.serve_port = static_cast<int>(port);
  }
  if (args.has("bind")) {
    if (!s.serve_port) throw cli::UsageError("--bind needs --serve");
    s.serve_bind = args.string("bind", "");
    in_addr address{};
    if (inet_pton(AF_INET, s.serve_bind.c_str(), &address) != 1)
      throw cli::UsageError("--bind: expected an IPv4 address such as 127.0.0.1 or 0.0.0.0, got '" + s.serve_bind + "'");
  }
  return s;
}



pipeline_command::Frames pipelineRun(const Settings& s) {
  return {s.views,  s.width,      s.height,     s.integrator, s.ert,        s.out,
          s.regions, s.json,      s.range,      s.background, s.serve_port, s.serve_bind,
          s.opacity_unit_distance};
}

// "N cells", or "V of N cells visible" when the transfer function hides some.
std::string cellsText(const pvr::TetMesh& mesh, const pvr::TetMesh& volume) {
  if (&volume == &mesh) return std::to_string(mesh.numCells()) + " cells";
  return std::to_string(volume.numCells()) + " of " + std::to_string(mesh.numCells()) + " cells visible";
}

// --error-report: the table on stdout and the CSV (scripts/plot_error_report.py charts it).
// `volume`: the cells of `mesh` the transfer function can see (or `mesh` itself).
int errorReport(const Settings& s, const pvr::TetMesh& mesh, const pvr::TetMesh& volume, const std::string& mesh_name,
                const pvr::TransferFunction& tf, bool convex) {
  const pvr::Camera camera = pvr::Camera::fitted(mesh.bounds(), s.width, s.height, s.views.front());
  const auto settings = pvr::defaultErrorSettings(s.report_ert);
  const pvr::ErrorReport report =
      pvr::runErrorReport(volume, camera, tf, settings, s.report_repeats, convex, s.range.value_or(mesh.valueRange()));
  const std::string csv = pvr::errorReportCsv(report);
  pvr::writeAtomically(s.report_csv, [&](std::ostream& out) { out << csv; });
  std::cout << "error report: " << mesh_name << " " << cellsText(mesh, volume) << ", " << s.width << "x" << s.height
            << ", view " << s.views.front().azimuth << "," << s.views.front().elevation << ", median of "
            << s.report_repeats << " renders; errors against " << report.reference.setting.name() << "\n"
            << pvr::errorReportTable(report) << "wrote " << s.report_csv.string()
            << " (chart: pvr-plot-error-report " << s.report_csv.string() << ", or scripts/plot_error_report.py)\n";
  return cli::kExitOk;
}

int run(int argc, char** argv, const par::MpiSession& session) {
  const cli::Parser parser = makeParser();
  const cli::Args args = parser.parse(argc, argv);
  if (args.has("help")) {
    if (session.isRoot()) std::cout << parser.usage();
    return cli::kExitOk;
  }
  if (args.has("version")) {
    if (session.isRoot()) std::cout << "pvr " << PVR_VERSION << "\n";
    return cli::kExitOk;
  }
  const Settings s = settingsFrom(args);
  const bool parallel = session.size() > 1;
  // The remap pipeline renders under mpirun, and for --serve on any number of ranks.
  const bool pipeline = parallel || s.serve_port.has_value();
  checkFrameMemory(s.width, s.height, session.size());
  if (parallel && (s.error_report || simulate_command::requested(args) || s.counts || args.has("write-mesh")))
    throw cli::UsageError("--error-report, --simulate, --counts and --write-mesh run in one process: start pvr without mpirun");
  if (args.has("write-mesh") && pvr::meshExtension(args.string("write-mesh", "")) != ".vtu")
    throw cli::UsageError("--write-mesh: expected a .vtu name, got '" + args.string("write-mesh", "") + "'");

  // Input: the transfer function first (cheap), then the mesh.
  if (!parallel && (args.has("portfolio") || args.has("adapt-speed") || args.has("no-sharing") ||
                    args.has("share-history") || args.has("serial-baseline")))
    throw cli::UsageError(
        "--portfolio, --adapt-speed, --no-sharing, --share-history and --serial-baseline need mpirun with more than one "
        "rank");
  if (!parallel && args.has("regions") && !simulate_command::requested(args))
    throw cli::UsageError("--regions needs mpirun with more than one rank, or --simulate K");
  if (args.has("dump-hypergraph") && !simulate_command::requested(args))
    throw cli::UsageError("--dump-hypergraph needs --simulate K");
  const auto read_start = std::chrono::steady_clock::now();
  const pvr::TransferFunction tf = pvr::TransferFunction::load(s.tf, s.opacity_unit_distance);
  // --serial-baseline: every rank reads the whole mesh too (what pvr without mpirun renders).
  const auto whole_mesh = [&s] { return s.mesh ? pvr::readMesh(*s.mesh) : pvr::makeDefaultScene(); };
  pvr::TetMesh mesh;
  std::string mesh_name = s.mesh ? s.mesh->path.filename().string() : "default-scene";
  // Under mpirun a PLOT3D pair is read by every rank, each its own chunk (rank 0 checks the headers
  // first, so a bad file gives one message); any other mesh rank 0 reads and hands out.
  if (pipeline && s.mesh && !s.mesh->q_path.empty()) {
    std::optional<pvr::Plot3dPair> pair;
    if (session.isRoot()) {
      pair.emplace(s.mesh->path, s.mesh->q_path, s.mesh->scalar);
      for (const std::string& w : pair->warnings()) std::cerr << "pvr: warning: " << w << "\n";
    }
    MPI_Barrier(session.comm());
    if (!session.isRoot()) pair.emplace(s.mesh->path, s.mesh->q_path, s.mesh->scalar);
    return pipeline_command::run(pipelineRun(s), args, session, nullptr, {.plot3d = &*pair}, mesh_name, tf, whole_mesh);
  }
  // A binary legacy VTK file too (rank 0 finds its sections first, so that a bad file gives one
  // message); ASCII files and other formats rank 0 reads whole.
  if (pipeline && s.mesh && s.mesh->q_path.empty() && pvr::meshExtension(s.mesh->path) == ".vtk") {
    std::optional<pvr::VtkLegacyParts> parts;
    int in_parts = 0;
    if (session.isRoot()) {
      parts = pvr::VtkLegacyParts::open(s.mesh->path, s.mesh->scalar);
      in_parts = parts ? 1 : 0;
    }
    MPI_Bcast(&in_parts, 1, MPI_INT, 0, session.comm());
    if (in_parts) {
      if (!session.isRoot()) parts = pvr::VtkLegacyParts::open(s.mesh->path, s.mesh->scalar);
      if (!parts) throw std::runtime_error(s.mesh->path.string() + ": changed while the ranks opened it");
      return pipeline_command::run(pipelineRun(s), args, session, nullptr, {.vtk = &*parts}, mesh_name, tf, whole_mesh);
    }
  }
  if (parallel && !session.isRoot())
    return pipeline_command::run(pipelineRun(s), args, session, &mesh, {}, mesh_name, tf, whole_mesh);
  if (s.mesh) {
    pvr::MeshReport report;
    mesh = pvr::readMesh(*s.mesh, &report);
    for (const std::string& w : report.warnings)
      std::cerr << "pvr: warning: " << w << "\n";  // each names its file
    if (!report.conforming())
      std::cerr << "pvr: warning: " << s.mesh->path.string() << ": " << report.summary() << "\n";
  } else {
    mesh = pvr::makeDefaultScene();
  }
  // One process renders the mesh it read: cells and nodes in the walk's memory order (the image
  // does not change). --simulate and mpirun keep the file's order, whose cell ranges are the
  // chunks a parallel simulation leaves and which every rank reads alike.
  if (args.has("write-mesh") && !simulate_command::requested(args)) pvr::writeVtu(args.string("write-mesh", ""), mesh);
  if (!pipeline && !simulate_command::requested(args)) pvr::orderAlongCurve(mesh);
  // Reading the transfer function and the mesh, splitting cells, building the adjacency, ordering.
  const double read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - read_start).count();

  if (simulate_command::requested(args))
    return simulate_command::run(args, mesh, s.views.front(), s.width, s.height, s.json, s.regions.value_or(""), &tf,
                                 s.range);

  if (pipeline) return pipeline_command::run(pipelineRun(s), args, session, &mesh, {}, mesh_name, tf, whole_mesh);

  // Cells the transfer function makes fully transparent are left out (renderer/visibility.h); the
  // camera keeps the whole mesh's bounds and the transfer function its value range.
  const pvr_app::SerialScene scene(mesh, tf, s.range);
  const pvr::TetMesh* volume = &scene.volume();
  if (s.error_report) return errorReport(s, mesh, *volume, mesh_name, tf, scene.convex());
  // Rendering threads: the machine's cores unless --threads says otherwise (the image is the same).
  const std::int64_t threads = args.integer("threads", std::max(1u, std::thread::hardware_concurrency()));
  if (threads < 1 || threads > 1024) throw cli::UsageError("--threads: N must be in [1, 1024]");
  for (size_t frame = 0; frame < s.views.size(); ++frame) {
    pvr_app::adviseHeapGrowth();
    const pvr::Camera camera = scene.camera(s.views[frame], s.width, s.height);
    pvr::RenderOptions options = scene.options();
    options.integrator = s.integrator;
    options.ert = s.ert;
    // A .vti carries the per-pixel figures beside the colour, for ParaView.
    const bool vti = s.out && pvr::imageExtension(*s.out) == ".vti";
    options.count_intersections = s.counts.has_value() || vti;
    options.record_depth = vti;
    options.threads = static_cast<int>(threads);
    const auto start = std::chrono::steady_clock::now();
    const pvr::RenderResult result = scene.render(camera, options);
    const double time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const pvr::RenderStats& st = result.stats;
    std::string image_name;
    if (s.out) {
      const std::filesystem::path path = frame_names::frameName(*s.out, frame, s.views.size());
      if (vti) {
        const std::vector<pvr::PixelArray> arrays{
            {"intersections", std::vector<float>(result.intersections.begin(), result.intersections.end())},
            {"entry_depth", result.entry_depth}};
        result.image.writeVti(path, arrays);
      } else {
        result.image.write(path, s.background);
      }
      image_name = path.string();
    }
    if (s.counts) {
      pvr::Image counts(s.width, s.height);
      for (int y = 0; y < s.height; ++y) {
        for (int x = 0; x < s.width; ++x) {
          float* p = counts.pixel(x, y);
          p[0] = p[1] = p[2] = static_cast<float>(result.intersections[static_cast<size_t>(y) * s.width + x]);
          p[3] = 1.0f;
        }
      }
      counts.writePfm(frame_names::frameName(*s.counts, frame, s.views.size()));
    }
    if (s.json) {
      std::string o = "{";
      o += "\"frame\": " + std::to_string(frame) + ", \"K\": " + std::to_string(session.size());
      o += ", \"mesh\": " + cli::jsonString(mesh_name);
      o += ", \"scalar\": " + cli::jsonString(mesh.scalarName());
      o += std::string(", \"constant_per_cell\": ") + (mesh.cellValues().empty() ? "false" : "true");
      o += ", \"range\": [" + cli::jsonNumber(scene.range().min) + ", " + cli::jsonNumber(scene.range().max) + "]";
      o += ", \"width\": " + std::to_string(s.width) + ", \"height\": " + std::to_string(s.height);
      o += ", \"view\": [" + cli::jsonNumber(s.views[frame].azimuth) + ", " + cli::jsonNumber(s.views[frame].elevation) + ", " +
           cli::jsonNumber(s.views[frame].zoom) + "]";
      o += ", \"integrator\": " + cli::jsonString(s.integrator.name()) + ", \"ert\": " + cli::jsonNumber(s.ert);
      o += ", \"cells\": " + std::to_string(mesh.numCells()) + ", \"nodes\": " + std::to_string(mesh.numNodes());
      o += ", \"visible_cells\": " + std::to_string(volume->numCells());
      o += std::string(", \"convex\": ") + (st.convex ? "true" : "false");
      o += ", \"threads\": " + std::to_string(threads);
      o += ", \"read_s\": " + cli::jsonNumber(read_s);
      o += ", \"time_s\": " + cli::jsonNumber(time_s) + ", \"setup_s\": " + cli::jsonNumber(st.setup_s) +
           ", \"walk_s\": " + cli::jsonNumber(st.walk_s);
      o += ", \"rays\": " + std::to_string(st.rays) + ", \"samples\": " + std::to_string(st.samples);
      o += ", \"segments\": " + std::to_string(st.segments) + ", \"steps\": " + std::to_string(st.steps);
      o += ", \"lost_rays\": " + std::to_string(st.lost_rays) + ", \"recast_rays\": " + std::to_string(st.recast_rays) +
           ", \"terminated_rays\": " + std::to_string(st.terminated_rays);
      o += ", \"steps_per_s\": " + cli::jsonNumber(time_s > 0.0 ? st.steps / time_s : 0.0);
      o += ", \"t_lr\": " + cli::jsonNumber(time_s) + ", \"t_frame\": " + cli::jsonNumber(time_s);
      if (!result.error_bounds.empty()) {
        o += ", \"tolerance\": " + cli::jsonNumber(s.integrator.tolerance);
        o += ", \"error_bound_max\": " + cli::jsonNumber(st.error_bound_max);
        o += ", \"error_bound_mean\": " + cli::jsonNumber(meanBound(result));
        o += ", \"corrected_share\": " +
             cli::jsonNumber(st.samples > 0 ? static_cast<double>(st.corrected_segments) / st.samples : 0.0);
        o += ", \"exact_share\": " + cli::jsonNumber(st.samples > 0 ? static_cast<double>(st.exact_segments) / st.samples : 0.0);
      }
      o += ", \"image\": " + (image_name.empty() ? std::string("null") : cli::jsonString(image_name));
      o += "}";
      std::cout << o << std::endl;
    } else {
      std::cout << "frame " << frame << ": " << mesh_name << " " << cellsText(mesh, *volume) << ", " << s.width << "x"
                << s.height << ", " << s.integrator.name() << ", " << time_s << " s, " << st.samples << " samples, "
                << st.segments << " segments"
                << (result.error_bounds.empty()
                        ? std::string()
                        : ", error bound " + cli::jsonNumber(st.error_bound_max) + " (mean " + cli::jsonNumber(meanBound(result)) +
                              "), corrected on " +
                              cli::jsonNumber(100.0 * st.corrected_segments / std::max<std::int64_t>(1, st.samples)) +
                              "% and exact on " + cli::jsonNumber(100.0 * st.exact_segments / std::max<std::int64_t>(1, st.samples)) +
                              "% of the segments")
                << (st.recast_rays ? ", " + std::to_string(st.recast_rays) + " rays recast cell by cell (" +
                                         std::to_string(st.lost_rays) + " walks lost)"
                                   : ", " + std::to_string(st.lost_rays) + " lost rays")
                << (image_name.empty() ? "" : ", wrote " + image_name) << "\n";
    }
  }
  return cli::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  pvr_app::configureHeap();  // before anything allocates much (apps/heap_pages.h)
  par::MpiSession session(&argc, &argv);
  // Under mpirun a failure on any rank ends every rank (no rank is left in a collective).
  auto fail = [&](const std::string& message, int code) {
    if (session.size() > 1) session.abort("pvr", message, code);
    std::cerr << "pvr: " << message << "\n";
    return code;
  };
  try {
    return run(argc, argv, session);
  } catch (const cli::UsageError& e) {
    if (session.size() == 1) std::cerr << "pvr: " << e.what() << "\n" << makeParser().usage();
    return session.size() > 1 ? fail(e.what(), cli::kExitUsage) : cli::kExitUsage;
  } catch (const pvr::MeshError& e) {
    return fail(e.what(), cli::kExitFailure);
  } catch (const pvr::TransferFunctionError& e) {
    return fail(e.what(), cli::kExitFailure);
  } catch (const pvr::ImageError& e) {
    return fail(e.what(), cli::kExitFailure);
  } catch (const pvr::CameraError& e) {
    return fail(e.what(), cli::kExitUsage);
  } catch (const pvr_app::WebServerError& e) {
    return fail(e.what(), cli::kExitFailure);
  } catch (const std::bad_alloc&) {
    // Most likely a K far beyond the mesh: the K-way tables of the remap hypergraph hold a count per
    // net and part, which grow with K whatever the mesh.
    return fail("out of memory; with --simulate or many ranks, try a smaller K, image or --clusters", cli::kExitFailure);
  } catch (const std::exception& e) {
    return fail(std::string("internal error: ") + e.what(), cli::kExitFailure);
  }
}
