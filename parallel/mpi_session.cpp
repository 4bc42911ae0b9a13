// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "parallel/mpi_session.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace par {

MpiSession::MpiSession(int* argc, char*** argv) {
  // FUNNELED: the partitioner may run helper threads (--threads); only the main thread calls MPI.
  int provided = MPI_THREAD_SINGLE;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  _threads_allowed = provided >= MPI_THREAD_FUNNELED;
  // Errors in MPI calls come back as codes we can report, instead of MPICH's own abort.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &_size);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

void MpiSession::abort(const std::string& program, const std::string& message, int code) const {
  // One write per message so that lines of different ranks do not interleave mid-line.
  const std::string line = program + ": rank " + std::to_string(_rank) + ": " + message + "\n";
  std::fwrite(line.data(), 1, line.size(), stderr);
  std::fflush(stderr);
  // mpiexec relays stderr through its proxies and tears them down on MPI_Abort; a short pause
  // lets the message through first (without it, it was lost in about one run of twenty).
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);  // MPI_Abort does not return; this keeps the compiler and a broken MPI honest
}

void broadcastText(MPI_Comm comm, std::string& text, bool idle_wait) {
  unsigned long long size = text.size();
  MPI_Request request;
  MPI_Ibcast(&size, 1, MPI_UNSIGNED_LONG_LONG, 0, comm, &request);
  for (int done = 0;;) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) break;
    if (idle_wait) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  text.resize(size);
  if (size > 0) MPI_Bcast(text.data(), static_cast<int>(size), MPI_CHAR, 0, comm);
}

int runOnAllRanks(const MpiSession& session, const std::string& program, const std::function<int()>& body,
                  const std::function<int(const std::exception&)>& code_for) {
  try {
    return body();
  } catch (const std::exception& e) {
    session.abort(program, e.what(), code_for(e));
  }
}

}  // namespace par
