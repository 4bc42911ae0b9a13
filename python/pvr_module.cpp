// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The Python module `pvr`: the partitioner and the sequential renderer from Python, with numpy
// arrays in and out. Every argument is checked before anything is built; a bad one raises
// ValueError with the argument's name (pybind11 turns std::invalid_argument into ValueError; a
// bad mesh or transfer-function file raises ValueError naming the file), never a crash.
//
//   import pvr
//   r = pvr.partition(4, [[0, 1], [1, 2], [2, 3]], k=2, eps=0.03)   # r.parts, r.km1, r.cut, ...
//   img = pvr.render()                       # the embedded default scene, (512, 512, 4) float32
//   img = pvr.render("mesh.vtu", view=(30, 20), size=(800, 600), tf="Viridis (matplotlib)")
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "apps/serial_scene.h"
#include "partitioner/hypergraph_builder.h"
#include "partitioner/partitioner.h"
#include "renderer/mesh/cell_order.h"
#include "renderer/generators.h"
#include "renderer/mesh/mesh_io.h"
#include "renderer/paraview_camera.h"

namespace py = pybind11;

namespace {

using IntArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

// A one-dimensional integer array from any sequence or array, named for the error message.
std::vector<std::int64_t> integers(const py::handle& values, const char* name) {
  IntArray array;
  try {
    array = IntArray::ensure(values);
  } catch (const py::error_already_set&) {
  }
  if (!array || array.ndim() != 1) throw std::invalid_argument(std::string(name) + ": expected a one-dimensional sequence of integers");
  const auto view = array.unchecked<1>();
  std::vector<std::int64_t> out(static_cast<size_t>(view.shape(0)));
  for (py::ssize_t i = 0; i < view.shape(0); ++i) out[static_cast<size_t>(i)] = view(i);
  return out;
}

template <typename T>
T narrowed(std::int64_t value, std::int64_t lo, std::int64_t hi, const std::string& what) {
  if (value < lo || value > hi)
    throw std::invalid_argument(what + " = " + std::to_string(value) + " is outside [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "]");
  return static_cast<T>(value);
}

struct PartitionResult {
  py::array_t<std::int32_t> parts;
  std::int64_t km1 = 0, cut = 0;
  double imbalance = 0.0;
  bool feasible = false;
  std::string infeasible_reason;
};

// nets: a list of pin lists, or a tuple (offsets, pins) in CSR form (offsets of length |E| + 1).
hgp::Hypergraph buildHypergraph(std::int64_t num_vertices, const py::object& nets, const py::object& vertex_weights,
                                const py::object& net_costs, const py::object& fixed) {
  const auto n = narrowed<hgp::VertexId>(num_vertices, 0, std::numeric_limits<hgp::VertexId>::max(), "num_vertices");
  std::vector<std::int64_t> offsets{0}, pins;
  if (py::isinstance<py::tuple>(nets) && py::len(nets) == 2) {
    const py::tuple csr = nets.cast<py::tuple>();
    offsets = integers(csr[0], "nets (CSR offsets)");
    pins = integers(csr[1], "nets (CSR pins)");
    if (offsets.empty() || offsets.front() != 0 || offsets.back() != static_cast<std::int64_t>(pins.size()))
      throw std::invalid_argument("nets: CSR offsets must start at 0 and end at len(pins) = " + std::to_string(pins.size()));
    for (size_t i = 1; i < offsets.size(); ++i)
      if (offsets[i] < offsets[i - 1]) throw std::invalid_argument("nets: CSR offsets decrease at net " + std::to_string(i - 1));
  } else {
    if (!py::isinstance<py::sequence>(nets) || py::isinstance<py::str>(nets))
      throw std::invalid_argument("nets: expected a list of pin lists or a tuple (offsets, pins)");
    for (const py::handle net : nets) {
      const std::vector<std::int64_t> net_pins = integers(net, "nets (a net)");
      pins.insert(pins.end(), net_pins.begin(), net_pins.end());
      offsets.push_back(static_cast<std::int64_t>(pins.size()));
    }
  }
  const auto num_nets = static_cast<std::int64_t>(offsets.size()) - 1;
  std::vector<std::int64_t> costs;
  if (!net_costs.is_none()) {
    costs = integers(net_costs, "net_costs");
    if (static_cast<std::int64_t>(costs.size()) != num_nets)
      throw std::invalid_argument("net_costs: " + std::to_string(costs.size()) + " costs for " + std::to_string(num_nets) + " nets");
  }
  hgp::HypergraphBuilder builder(n);
  builder.reserve(static_cast<hgp::NetId>(std::min<std::int64_t>(num_nets, std::numeric_limits<hgp::NetId>::max())),
                  static_cast<std::int64_t>(pins.size()));
  if (num_nets > std::numeric_limits<hgp::NetId>::max()) throw std::invalid_argument("nets: more than 2^31 - 1 nets");
  std::vector<hgp::VertexId> net;
  for (std::int64_t e = 0; e < num_nets; ++e) {
    net.clear();
    for (std::int64_t i = offsets[e]; i < offsets[e + 1]; ++i)
      net.push_back(narrowed<hgp::VertexId>(pins[i], 0, num_vertices - 1, "nets: pin " + std::to_string(i - offsets[e]) +
                                                                                  " of net " + std::to_string(e)));
    if (net.empty()) throw std::invalid_argument("nets: net " + std::to_string(e) + " has no pins");
    const hgp::Weight cost = costs.empty() ? 1 : costs[e];
    if (cost < 0) throw std::invalid_argument("net_costs: net " + std::to_string(e) + " costs " + std::to_string(cost) + " < 0");
    builder.addNet(net, cost);
  }
  if (!vertex_weights.is_none()) {
    std::vector<std::int64_t> w = integers(vertex_weights, "vertex_weights");
    if (static_cast<std::int64_t>(w.size()) != num_vertices)
      throw std::invalid_argument("vertex_weights: " + std::to_string(w.size()) + " weights for " + std::to_string(num_vertices) + " vertices");
    for (size_t v = 0; v < w.size(); ++v)
      if (w[v] < 0) throw std::invalid_argument("vertex_weights: vertex " + std::to_string(v) + " weighs " + std::to_string(w[v]) + " < 0");
    builder.setVertexWeights(std::vector<hgp::Weight>(w.begin(), w.end()));
  }
  if (!fixed.is_none()) {
    const std::vector<std::int64_t> f = integers(fixed, "fixed");
    if (static_cast<std::int64_t>(f.size()) != num_vertices)
      throw std::invalid_argument("fixed: " + std::to_string(f.size()) + " entries for " + std::to_string(num_vertices) + " vertices");
    std::vector<hgp::PartId> parts(f.size());
    for (size_t v = 0; v < f.size(); ++v)
      parts[v] = narrowed<hgp::PartId>(f[v], -1, hgp::kMaxParts - 1, "fixed[" + std::to_string(v) + "]");
    builder.setFixedParts(std::move(parts));
  }
  return std::move(builder).build();
}

PartitionResult partition(std::int64_t num_vertices, const py::object& nets, std::int64_t k, double eps,
                          const py::object& vertex_weights, const py::object& net_costs, const py::object& fixed,
                          const std::string& preset, std::uint64_t seed, const std::string& objective,
                          const std::string& mode, int threads) {
  hgp::Options options;
  options.k = narrowed<hgp::PartId>(k, 1, hgp::kMaxParts, "k");
  options.epsilon = eps;
  options.seed = seed;
  options.threads = threads;
  const auto parsed_preset = hgp::parsePreset(preset);
  if (!parsed_preset) throw std::invalid_argument("preset: '" + preset + "' (expected fast, default or quality)");
  options.preset = *parsed_preset;
  const auto parsed_objective = hgp::parseObjective(objective);
  if (!parsed_objective) throw std::invalid_argument("objective: '" + objective + "' (expected km1 or cut)");
  options.objective = *parsed_objective;
  const auto parsed_mode = hgp::parseMode(mode);
  if (!parsed_mode) throw std::invalid_argument("mode: '" + mode + "' (expected recursive or direct)");
  options.mode = *parsed_mode;
  const hgp::Hypergraph hg = buildHypergraph(num_vertices, nets, vertex_weights, net_costs, fixed);
  hgp::Result r;
  {
    py::gil_scoped_release release;
    r = hgp::partition(hg, options);
  }
  PartitionResult out;
  out.parts = py::array_t<std::int32_t>(static_cast<py::ssize_t>(r.parts.size()));
  std::memcpy(out.parts.mutable_data(), r.parts.data(), r.parts.size() * sizeof(std::int32_t));
  out.km1 = r.km1;
  out.cut = r.cut;
  out.imbalance = r.imbalance;
  out.feasible = r.feasible;
  out.infeasible_reason = r.infeasible_reason;
  return out;
}

// The image as a (height, width, 4) float32 array: premultiplied RGBA, row 0 at the top, as pvr
// writes its PNG and PFM files.
py::object render(const std::optional<std::string>& mesh_path, const std::optional<std::string>& q,
                          const std::optional<std::string>& scalar, const std::string& cell_data,
                          std::pair<double, double> view, double zoom, const std::optional<std::string>& camera, std::pair<int, int> size, const std::optional<std::string>& tf,
                          const std::string& integrator, const std::optional<std::pair<double, double>>& range,
                          int threads, bool arrays) {
  const auto [width, height] = size;
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    throw std::invalid_argument("size: width and height must be in [1, 16384], got (" + std::to_string(width) + ", " +
                                std::to_string(height) + ")");
  if (threads < 0 || threads > 1024) throw std::invalid_argument("threads: must be in [0, 1024] (0: every core)");
  if (!(zoom > 0.0)) throw std::invalid_argument("zoom: must be > 0");
  std::optional<pvr::ValueRange> value_range;
  if (range) {
    if (!(range->first < range->second)) throw std::invalid_argument("range: expected (min, max) with min < max");
    value_range = pvr::ValueRange{range->first, range->second};
  }
  const pvr::IntegratorSpec integrator_spec = pvr::IntegratorSpec::parse(integrator);
  const pvr::TransferFunction transfer = pvr::TransferFunction::load(tf.value_or(pvr::defaultTransferName(mesh_path.has_value())));
  pvr::TetMesh mesh;
  if (mesh_path) {
    pvr::MeshSource source{*mesh_path, q.value_or(""), scalar.value_or(""), pvr::CellData::kConstant};
    const auto parsed_cell_data = pvr::parseCellData(cell_data);
    if (!parsed_cell_data) throw std::invalid_argument("cell_data: '" + cell_data + "' (expected constant or to-points)");
    source.cell_data = *parsed_cell_data;
    pvr::MeshReport report;
    mesh = pvr::readMesh(source, &report);
    const py::object warn = py::module_::import("warnings").attr("warn");
    for (const std::string& w : report.warnings) warn(w);
    if (!report.conforming()) warn(*mesh_path + ": " + report.summary());
  } else {
    if (q || scalar) throw std::invalid_argument("q and scalar need a mesh path");
    mesh = pvr::makeDefaultScene();
  }
  pvr::orderAlongCurve(mesh);
  const pvr_app::SerialScene scene(mesh, transfer, value_range);
  pvr::ViewAngles angles{view.first, view.second, zoom};
  if (camera) angles.look_at = pvr::cameraFromUser(*camera);
  const pvr::Camera fitted = scene.camera(angles, width, height);
  pvr::RenderOptions options = scene.options();
  options.integrator = integrator_spec;
  options.threads = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  options.count_intersections = arrays;
  options.record_depth = arrays;
  pvr::RenderResult result;
  {
    py::gil_scoped_release release;
    result = scene.render(fitted, options);
  }
  py::array_t<float> image({height, width, 4});
  float* out = image.mutable_data();
  for (int y = 0; y < height; ++y) std::memcpy(out + static_cast<size_t>(y) * width * 4, result.image.pixel(0, y), sizeof(float) * 4 * width);
  if (!arrays) return image;
  // The per-pixel figures pvr writes into a .vti, as (height, width) arrays.
  py::array_t<std::uint32_t> intersections({height, width});
  std::memcpy(intersections.mutable_data(), result.intersections.data(), result.intersections.size() * sizeof(std::uint32_t));
  py::array_t<float> depth({height, width});
  std::memcpy(depth.mutable_data(), result.entry_depth.data(), result.entry_depth.size() * sizeof(float));
  py::dict figures;
  figures["intersections"] = intersections;
  figures["entry_depth"] = depth;
  return py::make_tuple(image, figures);
}

}  // namespace

PYBIND11_MODULE(pvr, m) {
  m.doc() = "pvr: hypergraph partitioning (hgp::partition) and volume rendering of tetrahedral meshes";
  m.attr("__version__") = PVR_VERSION;
  // A bad mesh or transfer-function file is a bad argument too: ValueError naming the file.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const pvr::MeshError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const pvr::TransferFunctionError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const pvr::CameraError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::out_of_range& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<PartitionResult>(m, "Partition", "A K-way partition and its figures, recomputed from scratch")
      .def_readonly("parts", &PartitionResult::parts, "part of each vertex, int32 in [0, k)")
      .def_readonly("km1", &PartitionResult::km1, "sum over nets of cost * (parts touched - 1)")
      .def_readonly("cut", &PartitionResult::cut, "sum of the costs of nets touching more than one part")
      .def_readonly("imbalance", &PartitionResult::imbalance, "heaviest part / ceil(W / k) - 1")
      .def_readonly("feasible", &PartitionResult::feasible, "every part within (1 + eps) * ceil(W / k)")
      .def_readonly("infeasible_reason", &PartitionResult::infeasible_reason, "why not, when not feasible")
      .def("__repr__", [](const PartitionResult& r) {
        return "<pvr.Partition km1=" + std::to_string(r.km1) + " cut=" + std::to_string(r.cut) +
               " imbalance=" + std::to_string(r.imbalance) + (r.feasible ? " feasible>" : " infeasible>");
      });

  m.def("partition", &partition, py::arg("num_vertices"), py::arg("nets"), py::arg("k"), py::arg("eps") = 0.03,
        py::arg("vertex_weights") = py::none(), py::arg("net_costs") = py::none(), py::arg("fixed") = py::none(),
        py::arg("preset") = "default", py::arg("seed") = 1, py::arg("objective") = "km1", py::arg("mode") = "recursive",
        py::arg("threads") = 1,
        "Balanced k-way partition of a hypergraph minimizing km1 (or the cut).\n\n"
        "nets: a list of pin lists (0-based vertex ids) or a tuple (offsets, pins) in CSR form.\n"
        "vertex_weights, net_costs: integers >= 0 (default 1); fixed: a part in [0, k) or -1 per vertex.\n"
        "preset: fast | default | quality; objective: km1 | cut; mode: recursive | direct.\n"
        "The same arguments and seed give the same partition for any number of threads.");

  m.def("render", &render, py::arg("mesh") = py::none(), py::arg("q") = py::none(), py::arg("scalar") = py::none(),
        py::arg("cell_data") = "constant", py::arg("view") = std::pair<double, double>{30.0, 20.0}, py::arg("zoom") = 1.0, py::arg("camera") = py::none(),
        py::arg("size") = std::pair<int, int>{512, 512}, py::arg("tf") = py::none(), py::arg("integrator") = "midpoint",
        py::arg("range") = py::none(), py::arg("threads") = 0, py::arg("arrays") = false,
        "Renders a tetrahedral mesh (.vtk, .vtu, .pvtu, or a PLOT3D grid with q=) or, without one, the\n"
        "embedded default scene; returns a (height, width, 4) float32 array, premultiplied RGBA, row 0 on top.\n"
        "view: (azimuth, elevation) in degrees, or camera: ParaView's 'POS;FOCAL;UP[;ANGLE]' or a .pvcc file;\n"
        "size: (width, height); tf: a preset or a file as pvr --tf\n"
        "(default: pvr's, 'default' for a mesh, 'scene' for the default scene);\n"
        "integrator: midpoint | samples:N | exact | adaptive:T; range: (min, max) of the transfer function.\n"
        "arrays=True returns (image, {'intersections': uint32, 'entry_depth': float32}), each (height, width):\n"
        "the ray-cell intersections and where the ray enters the volume (NaN where it misses), as pvr's .vti.");
}
