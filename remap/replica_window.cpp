// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
#include "remap/replica_window.h"

#include <algorithm>
#include <stdexcept>

namespace remap {

ReplicaWindow::ReplicaWindow(std::vector<Rank> owners, ReplicaPolicy policy)
    : _owners(std::move(owners)),
      _keep(policy.keep_replicas),
      _release(policy.keep_replicas && policy.release_owned),
      _kept(policy.keep_replicas ? std::max(1, policy.kept_frames) : 1),
      _helping(std::max(0, policy.helping_frames)),
      _holders(holdersFromOwners(_owners)) {}

std::vector<Rank> ReplicaWindow::ownersAfter(const ClusterRanks& coverage) const {
  if (coverage.offsets.size() != _owners.size() + 1)
    throw std::invalid_argument("replica window: a coverage of " + std::to_string(coverage.offsets.size() - 1) +
                                " clusters for " + std::to_string(_owners.size()));
  std::vector<Rank> owners = _owners;
  if (!_release) return owners;
  for (ClusterId c = 0; c < static_cast<ClusterId>(owners.size()); ++c) {
    const auto covers = coverage.of(c);  // sorted
    if (!covers.empty() && !std::binary_search(covers.begin(), covers.end(), owners[c])) owners[c] = covers.front();
  }
  return owners;
}

ClusterRanks ReplicaWindow::holdersWith(const ClusterRanks& coverage, int frames_back) const {
  ClusterRanks out = nextHolders(ownersAfter(coverage), coverage);
  for (int i = 0; i < frames_back && i < static_cast<int>(_history.size()); ++i) out = mergeRanks(out, _history[i]);
  return out;
}

ClusterRanks ReplicaWindow::volumesAfter(const ClusterRanks& coverage) const {
  return holdersWith(coverage, _kept - 1 + _helping);
}

bool ReplicaWindow::covered(ClusterId c, Rank rank, int from, int to) const {
  for (int i = std::max(1, from); i <= to && i <= static_cast<int>(_history.size()); ++i) {
    const auto covers = _history[i - 1].of(c);
    if (std::binary_search(covers.begin(), covers.end(), rank)) return true;
  }
  return false;
}

void ReplicaWindow::advance(ClusterRanks coverage) {
  if (coverage.offsets.size() != _owners.size() + 1)
    throw std::invalid_argument("replica window: a coverage of " + std::to_string(coverage.offsets.size() - 1) +
                                " clusters for " + std::to_string(_owners.size()));
  if (_keep) _holders = holdersWith(coverage, _kept - 1);
  _owners = ownersAfter(coverage);
  _history.push_front(std::move(coverage));
  while (static_cast<int>(_history.size()) > _kept + _helping) _history.pop_back();
}

}  // namespace remap
