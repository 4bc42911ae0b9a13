// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// exchangeAll: byte counts first (MPI_Alltoall), then one MPI_Alltoallv of the payloads.
#pragma once

#include <climits>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace par {

template <typename T>
std::vector<T> exchangeAll(MPI_Comm comm, const std::vector<std::vector<T>>& send) {
  static_assert(std::is_trivially_copyable_v<T>);
  int size = 1;
  MPI_Comm_size(comm, &size);
  if (static_cast<int>(send.size()) != size) throw std::invalid_argument("exchangeAll: one list per rank needed");
  std::vector<int> send_counts(size), recv_counts(size), send_displs(size), recv_displs(size);
  std::int64_t send_total = 0;
  for (int r = 0; r < size; ++r) {
    const std::int64_t bytes = static_cast<std::int64_t>(send[r].size() * sizeof(T));
    if (send_total + bytes > INT_MAX) throw std::runtime_error("exchangeAll: more than 2 GiB in one exchange");
    send_counts[r] = static_cast<int>(bytes);
    send_displs[r] = static_cast<int>(send_total);
    send_total += bytes;
  }
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, comm);
  std::int64_t recv_total = 0;
  for (int r = 0; r < size; ++r) {
    if (recv_total + recv_counts[r] > INT_MAX) throw std::runtime_error("exchangeAll: more than 2 GiB in one exchange");
    recv_displs[r] = static_cast<int>(recv_total);
    recv_total += recv_counts[r];
  }
  std::vector<std::byte> out_bytes(static_cast<size_t>(send_total));
  for (int r = 0; r < size; ++r)
    if (!send[r].empty()) std::memcpy(out_bytes.data() + send_displs[r], send[r].data(), send[r].size() * sizeof(T));
  std::vector<T> received(static_cast<size_t>(recv_total) / sizeof(T));
  MPI_Alltoallv(out_bytes.data(), send_counts.data(), send_displs.data(), MPI_BYTE, received.data(), recv_counts.data(),
                recv_displs.data(), MPI_BYTE, comm);
  return received;
}

}  // namespace par
