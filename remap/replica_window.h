// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// Who holds which cluster when a frame starts, and the coverages of the last remaps behind it.
// A rank holds the clusters it owns (at first the static distribution) and the copies the last
// remaps sent it. With release_owned, a cluster whose owner's region no longer needs it changes
// owner after the remap, to the lowest rank whose region does (which holds a copy by then), and the
// old owner keeps it only as the window below would keep a copy: what a rank holds then follows
// what its regions need, not the chunk it started with. With H_i the coverage of the remap i
// frames back (H_1 the last one's):
//   - held, as the models see it: owner ∪ H_1 ∪ … ∪ H_kept (with replicas dropped, the owner
//     alone: every frame sends each needed cluster from its owner again, the thesis's model);
//   - kept beyond that, for helping only (pixel sharing draws other ranks' pixels from them; the
//     models do not count them): H_kept+1 … H_kept+helping.
// `pvr --simulate` keeps one window per model and the MPI pipeline one per run, so both decide
// what a rank holds by the same rule.
#pragma once

#include <deque>
#include <vector>

#include "remap/metrics.h"

namespace remap {

struct ReplicaPolicy {
  bool keep_replicas = true;  // off: the models see the static owners only
  int kept_frames = 1;        // with keep_replicas: remaps whose copies count as held (at least 1)
  int helping_frames = 0;     // further remaps whose copies stay for helping only
  bool release_owned = false; // with keep_replicas: owners pass on clusters their regions no longer need
};

class ReplicaWindow {
 public:
  ReplicaWindow(std::vector<Rank> owners, ReplicaPolicy policy);

  const std::vector<Rank>& owners() const { return _owners; }
  // Who holds each cluster as the frame starts, as the models and the migration plan see it.
  const ClusterRanks& holders() const { return _holders; }
  // Remaps whose copies count as held: kept_frames with replicas kept, else 1 (the current one's).
  int keptFrames() const { return _kept; }
  int helpingFrames() const { return _helping; }
  bool keepsReplicas() const { return _keep; }

  // Each cluster's owner once the remap with this coverage is done (owners() without release_owned).
  std::vector<Rank> ownersAfter(const ClusterRanks& coverage) const;
  // What ranks will hold once the remap with this coverage is done, helping copies included:
  // ownersAfter ∪ coverage ∪ H_1 … H_{kept-1+helping}.
  ClusterRanks volumesAfter(const ClusterRanks& coverage) const;
  // Whether `rank` is in H_from … H_to for cluster c (H beyond the history: no).
  bool covered(ClusterId c, Rank rank, int from, int to) const;
  // The remap with this coverage is done: the holders of the next frame, the history one deeper.
  void advance(ClusterRanks coverage);

 private:
  // ownersAfter ∪ coverage ∪ H_1 … H_frames_back.
  ClusterRanks holdersWith(const ClusterRanks& coverage, int frames_back) const;

  std::vector<Rank> _owners;
  bool _keep, _release;
  int _kept, _helping;
  ClusterRanks _holders;
  std::deque<ClusterRanks> _history;  // H_1, H_2, …: at most kept + helping
};

}  // namespace remap
