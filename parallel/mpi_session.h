// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// One MPI run: initialisation and finalisation (RAII), this rank's number and the number of
// ranks, and the failure rule of the product: a failure on any rank prints its message with the
// rank and aborts every rank with a non-zero code (MPI_Abort), so no rank is left waiting in a
// collective and nothing deadlocks.
#pragma once

#include <mpi.h>

#include <functional>
#include <string>

namespace par {

using Rank = int;

class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  Rank rank() const { return _rank; }
  int size() const { return _size; }
  bool isRoot() const { return _rank == 0; }
  MPI_Comm comm() const { return MPI_COMM_WORLD; }
  // Whether the MPI library lets this process run threads beside the one calling MPI.
  bool threadsAllowed() const { return _threads_allowed; }

  // Prints "PROGRAM: rank R: message" on stderr and aborts all ranks with `code`.
  [[noreturn]] void abort(const std::string& program, const std::string& message, int code) const;

 private:
  Rank _rank = 0;
  int _size = 1;
  bool _threads_allowed = false;
};

// Rank 0's `text`, on every rank (collective). With `idle_wait` the other ranks wait in short
// sleeps rather than in MPI's busy loop: for ranks that may wait minutes for a viewer's next
// request, on cores they share with it.
void broadcastText(MPI_Comm comm, std::string& text, bool idle_wait);

// Runs `body` on every rank; an exception escaping it on any rank aborts the whole run with
// exit code `code_for(exception)` after printing its message with the rank. Returns body's code.
int runOnAllRanks(const MpiSession& session, const std::string& program, const std::function<int()>& body,
                  const std::function<int(const std::exception&)>& code_for);

}  // namespace par
