// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// doctest main for tests that run under mpiexec: every rank runs every test case (collectives
// need all ranks), only rank 0 prints, and the exit code is the worst over all ranks.
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include "parallel/mpi_session.h"

int main(int argc, char** argv) {
  par::MpiSession session(&argc, &argv);
  doctest::Context context(argc, argv);
  if (!session.isRoot()) context.setOption("out", "/dev/null");
  int failed = context.run() != 0 ? 1 : 0;
  int any_failed = 0;
  MPI_Allreduce(&failed, &any_failed, 1, MPI_INT, MPI_MAX, session.comm());
  return any_failed;
}
