// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Failure-propagation probe for mpi_abort_test.sh: the last rank throws while every other rank
// waits in a barrier it will never leave on its own. runOnAllRanks must abort them all.
#include <stdexcept>

#include "parallel/mpi_session.h"

int main(int argc, char** argv) {
  par::MpiSession session(&argc, &argv);
  return par::runOnAllRanks(
      session, "mpi_abort_probe",
      [&] {
        if (session.rank() == session.size() - 1) throw std::runtime_error("simulated failure reading mesh.vtk");
        MPI_Barrier(session.comm());
        return 0;
      },
      [](const std::exception&) { return 3; });
}
