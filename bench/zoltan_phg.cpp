// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// zoltan_phg: the peer partitioner of bench/hypergraph_suite.py. Reads an hMETIS file (fmt 0, 1,
// 10, 11) with the project's reader, gives it to Zoltan's hypergraph partitioner PHG in one MPI
// process (LB_METHOD=HYPERGRAPH, HYPERGRAPH_PACKAGE=PHG, LB_APPROACH=PARTITION, km1 objective
// PHG_CUT_OBJECTIVE=CONNECTIVITY, vertex weights and net costs, a seed), writes the partition, one
// 0-based part per line, and prints one JSON line with Zoltan's partitioning time (no file I/O).
// The suite recomputes km1, cut and balance from the file itself, as it does for hgpart.
//
//   zoltan_phg FILE.hgr -k K [-e EPS] [--seed S] [-f FILE.fix] [--partition-file OUT.part]
//
// Zoltan's balance rule: every part at most IMBALANCE_TOL = 1 + EPS times the average W / k. Its
// other parameters keep their defaults (nets with more than PHG_EDGE_SIZE_THRESHOLD = 25% of the
// vertices are left out of its partitioning, and still counted by the suite's checker).
// Exit codes as the project's CLIs: 0 done, 1 bad input or Zoltan failed, 2 bad usage.
// Debian's Zoltan is built on Open MPI; bench/CMakeLists.txt compiles this file against those
// headers, not against the MPICH the rest of the project uses.
#include <mpi.h>
#include <zoltan.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "partitioner/hmetis_io.h"

namespace {

struct Options {
  std::string hgr, fix, partition_file;
  int k = 0;
  double eps = 0.03;
  unsigned seed = 1;
  bool help = false;
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const char* kUsage =
    "usage: zoltan_phg FILE.hgr -k K [-e EPS] [--seed S] [-f FILE.fix] [--partition-file OUT.part]\n";

Options parseArgs(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(a + ": missing value");
      return argv[++i];
    };
    try {
      if (a == "-h" || a == "--help") o.help = true;
      else if (a == "-k") o.k = std::stoi(value());
      else if (a == "-e" || a == "--epsilon") o.eps = std::stod(value());
      else if (a == "--seed") o.seed = static_cast<unsigned>(std::stoul(value()));
      else if (a == "-f" || a == "--fixed") o.fix = value();
      else if (a == "--partition-file") o.partition_file = value();
      else if (!a.empty() && a[0] != '-' && o.hgr.empty()) o.hgr = a;
      else throw UsageError("unknown argument '" + a + "'");
    } catch (const std::logic_error& e) {  // std::stoi and friends
      if (dynamic_cast<const UsageError*>(&e)) throw;
      throw UsageError(a + ": not a number");
    }
  }
  if (o.help) return o;
  if (o.hgr.empty()) throw UsageError("no FILE.hgr given");
  if (o.k < 1) throw UsageError("-k: K must be at least 1");
  if (!(o.eps >= 0.0 && o.eps < 10.0)) throw UsageError("-e: EPS must be in [0, 10)");
  return o;
}

// ---- Zoltan's query functions over the hypergraph: vertices are objects, nets are edges ----

struct Query {
  const hgp::Hypergraph* hg;
  std::vector<hgp::PartId> fixed;  // empty or one entry per vertex, -1 = free
};

int numObjects(void* data, int* ierr) {
  *ierr = ZOLTAN_OK;
  return static_cast<int>(static_cast<Query*>(data)->hg->numVertices());
}

void objectList(void* data, int, int, ZOLTAN_ID_PTR gids, ZOLTAN_ID_PTR lids, int weight_dim, float* weights,
                int* ierr) {
  const hgp::Hypergraph& hg = *static_cast<Query*>(data)->hg;
  for (hgp::VertexId v = 0; v < hg.numVertices(); ++v) {
    gids[v] = lids[v] = static_cast<ZOLTAN_ID_TYPE>(v);
    if (weight_dim == 1) weights[v] = static_cast<float>(hg.vertexWeight(v));
  }
  *ierr = ZOLTAN_OK;
}

void hypergraphSize(void* data, int* num_lists, int* num_pins, int* format, int* ierr) {
  const hgp::Hypergraph& hg = *static_cast<Query*>(data)->hg;
  *num_lists = static_cast<int>(hg.numNets());
  *num_pins = static_cast<int>(hg.numPins());
  *format = ZOLTAN_COMPRESSED_EDGE;
  *ierr = ZOLTAN_OK;
}

void hypergraphPins(void* data, int, int num_nets, int num_pins, int format, ZOLTAN_ID_PTR net_gids, int* net_offsets,
                    ZOLTAN_ID_PTR pin_gids, int* ierr) {
  const hgp::Hypergraph& hg = *static_cast<Query*>(data)->hg;
  if (format != ZOLTAN_COMPRESSED_EDGE || num_nets != hg.numNets() || num_pins != hg.numPins()) {
    *ierr = ZOLTAN_FATAL;
    return;
  }
  for (hgp::NetId n = 0; n < hg.numNets(); ++n) {
    net_gids[n] = static_cast<ZOLTAN_ID_TYPE>(n);
    net_offsets[n] = static_cast<int>(hg.netOffsets()[n]);
  }
  for (std::int64_t i = 0; i < hg.numPins(); ++i) pin_gids[i] = static_cast<ZOLTAN_ID_TYPE>(hg.pinArray()[i]);
  *ierr = ZOLTAN_OK;
}

void netWeightsSize(void* data, int* num_nets, int* ierr) {
  *num_nets = static_cast<int>(static_cast<Query*>(data)->hg->numNets());
  *ierr = ZOLTAN_OK;
}

void netWeights(void* data, int, int, int num_nets, int weight_dim, ZOLTAN_ID_PTR net_gids, ZOLTAN_ID_PTR,
                float* weights, int* ierr) {
  const hgp::Hypergraph& hg = *static_cast<Query*>(data)->hg;
  for (int n = 0; n < num_nets; ++n) {
    net_gids[n] = static_cast<ZOLTAN_ID_TYPE>(n);
    for (int d = 0; d < weight_dim; ++d) weights[n * weight_dim + d] = static_cast<float>(hg.netCost(n));
  }
  *ierr = ZOLTAN_OK;
}

int numFixed(void* data, int* ierr) {
  *ierr = ZOLTAN_OK;
  int count = 0;
  for (hgp::PartId p : static_cast<Query*>(data)->fixed) count += p >= 0;
  return count;
}

void fixedList(void* data, int, int, ZOLTAN_ID_PTR gids, int* parts, int* ierr) {
  const std::vector<hgp::PartId>& fixed = static_cast<Query*>(data)->fixed;
  int i = 0;
  for (size_t v = 0; v < fixed.size(); ++v) {
    if (fixed[v] < 0) continue;
    gids[i] = static_cast<ZOLTAN_ID_TYPE>(v);
    parts[i++] = fixed[v];
  }
  *ierr = ZOLTAN_OK;
}

void setParam(Zoltan_Struct* zz, const char* name, const std::string& value) {
  if (Zoltan_Set_Param(zz, name, value.c_str()) != ZOLTAN_OK)
    throw std::runtime_error(std::string("Zoltan rejected parameter ") + name + "=" + value);
}

// Partitions and returns the part of every vertex; `seconds` gets Zoltan_LB_Partition's time.
std::vector<hgp::PartId> partition(const Options& o, Query& query, double& seconds) {
  Zoltan_Struct* zz = Zoltan_Create(MPI_COMM_WORLD);
  if (!zz) throw std::runtime_error("Zoltan_Create failed");
  setParam(zz, "DEBUG_LEVEL", "0");
  setParam(zz, "LB_METHOD", "HYPERGRAPH");
  setParam(zz, "HYPERGRAPH_PACKAGE", "PHG");
  setParam(zz, "LB_APPROACH", "PARTITION");
  setParam(zz, "PHG_CUT_OBJECTIVE", "CONNECTIVITY");
  setParam(zz, "NUM_GLOBAL_PARTS", std::to_string(o.k));
  setParam(zz, "IMBALANCE_TOL", std::to_string(1.0 + o.eps));
  setParam(zz, "OBJ_WEIGHT_DIM", "1");
  setParam(zz, "EDGE_WEIGHT_DIM", "1");
  setParam(zz, "NUM_GID_ENTRIES", "1");
  setParam(zz, "NUM_LID_ENTRIES", "1");
  setParam(zz, "RETURN_LISTS", "PARTS");  // every object with its part, not only the moved ones
  setParam(zz, "SEED", std::to_string(o.seed));  // Zoltan_Srand: the whole run depends on it alone
  Zoltan_Set_Num_Obj_Fn(zz, numObjects, &query);
  Zoltan_Set_Obj_List_Fn(zz, objectList, &query);
  Zoltan_Set_HG_Size_CS_Fn(zz, hypergraphSize, &query);
  Zoltan_Set_HG_CS_Fn(zz, hypergraphPins, &query);
  Zoltan_Set_HG_Size_Edge_Wts_Fn(zz, netWeightsSize, &query);
  Zoltan_Set_HG_Edge_Wts_Fn(zz, netWeights, &query);
  if (!query.fixed.empty()) {
    Zoltan_Set_Num_Fixed_Obj_Fn(zz, numFixed, &query);
    Zoltan_Set_Fixed_Obj_List_Fn(zz, fixedList, &query);
  }

  int changes = 0, num_gid = 0, num_lid = 0, num_import = 0, num_export = 0;
  ZOLTAN_ID_PTR import_gids = nullptr, import_lids = nullptr, export_gids = nullptr, export_lids = nullptr;
  int *import_procs = nullptr, *import_parts = nullptr, *export_procs = nullptr, *export_parts = nullptr;
  const double start = MPI_Wtime();
  const int rc = Zoltan_LB_Partition(zz, &changes, &num_gid, &num_lid, &num_import, &import_gids, &import_lids,
                                     &import_procs, &import_parts, &num_export, &export_gids, &export_lids,
                                     &export_procs, &export_parts);
  seconds = MPI_Wtime() - start;
  std::vector<hgp::PartId> parts(static_cast<size_t>(query.hg->numVertices()), hgp::kInvalidPart);
  if (rc == ZOLTAN_OK || rc == ZOLTAN_WARN)
    for (int i = 0; i < num_export; ++i) parts[export_gids[i]] = export_parts[i];
  Zoltan_LB_Free_Part(&import_gids, &import_lids, &import_procs, &import_parts);
  Zoltan_LB_Free_Part(&export_gids, &export_lids, &export_procs, &export_parts);
  Zoltan_Destroy(&zz);
  if (rc != ZOLTAN_OK && rc != ZOLTAN_WARN) throw std::runtime_error("Zoltan_LB_Partition failed (" + std::to_string(rc) + ")");
  for (size_t v = 0; v < parts.size(); ++v)
    if (parts[v] < 0 || parts[v] >= o.k)
      throw std::runtime_error("Zoltan left vertex " + std::to_string(v + 1) + " without a part in [0, k)");
  return parts;
}

}  // namespace

int main(int argc, char** argv) {
  // Debian ships Open MPI's library without its launcher: a singleton that starts no daemon.
  setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
  MPI_Init(&argc, &argv);
  int exit_code = 0;
  try {
    const Options o = parseArgs(argc, argv);
    if (o.help) {
      std::cout << kUsage;
      MPI_Finalize();
      return 0;
    }
    float version = 0.0f;
    if (Zoltan_Initialize(argc, argv, &version) != ZOLTAN_OK) throw std::runtime_error("Zoltan_Initialize failed");
    const auto read_start = std::chrono::steady_clock::now();
    const hgp::HgrFile file = hgp::readHgr(o.hgr);
    Query query{&file.hypergraph, {}};
    if (!o.fix.empty())
      query.fixed = hgp::readFixFile(o.fix, file.hypergraph.numVertices(), static_cast<hgp::PartId>(o.k));
    const double read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - read_start).count();
    double seconds = 0.0;
    const std::vector<hgp::PartId> parts = partition(o, query, seconds);
    if (!o.partition_file.empty()) hgp::writePartition(o.partition_file, parts);
    std::printf("{\"tool\": \"zoltan-phg\", \"zoltan_version\": %.2f, \"k\": %d, \"eps\": %g, \"seed\": %u, "
                "\"time_s\": %.6f, \"read_s\": %.6f}\n",
                version, o.k, o.eps, o.seed, seconds, read_s);
  } catch (const UsageError& e) {
    std::cerr << "zoltan_phg: " << e.what() << "\n" << kUsage;
    exit_code = 2;
  } catch (const hgp::ParseError& e) {
    std::cerr << "zoltan_phg: " << e.what() << "\n";
    exit_code = 1;
  } catch (const std::exception& e) {
    std::cerr << "zoltan_phg: " << e.what() << "\n";
    exit_code = 1;
  }
  MPI_Finalize();
  return exit_code;
}
