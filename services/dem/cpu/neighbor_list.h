// Verlet neighbour list with a skin: built from the cell grid only when some particle has moved
// more than half the skin since the last build, so most steps scan a short list instead of 27
// cells. Half list: each pair once, owned by the partner with the smaller persistent id (so
// ownership, and the Mindlin history the owner keeps, survive re-sorting). The owner evaluates
// the contact and leaves the partner's reaction in a per-pair slot; the partner gathers its
// reactions through the reverse list. No atomics, a fixed summation order, each contact once.
#pragma once

#include <vector>

#include "dem/cpu/cell_grid.h"

namespace pdsim {

class NeighborList {
 public:
  void configure(double skin) { skin_ = skin; }
  double skin() const { return skin_; }

  // Lists, for each particle, the others of its cavity within r_i + r_j + skin that it owns
  // (grid order), and the reverse lists.
  template <class T>
  void build(const std::vector<V3<T>>& x, const std::vector<T>& radius,
             const std::vector<int>& cavity, const std::vector<int>& id, CellGrid* grid);

  // True when a particle moved more than skin/2 since the build (a pair may then be missing).
  template <class T>
  bool stale(const std::vector<V3<T>>& x) const;

  // Pairs owned by i: k in [first(i), first(i + 1)), partner partner(k).
  size_t first(size_t i) const { return static_cast<size_t>(start_[i]); }
  size_t partner(size_t k) const { return static_cast<size_t>(index_[k]); }
  size_t pair_count() const { return index_.size(); }
  // Pairs in which i is the partner: their indices k.
  const int* reverse_begin(size_t i) const { return reverse_.data() + reverse_start_[i]; }
  const int* reverse_end(size_t i) const { return reverse_.data() + reverse_start_[i + 1]; }
  // Positions at the last build: a checkpoint keeps them so that a restart rebuilds the very
  // same list (the neighbour order fixes the summation order).
  std::vector<V3d>& reference() { return reference_; }
  const std::vector<V3d>& reference() const { return reference_; }
  bool built() const { return !start_.empty(); }
  void invalidate() { start_.clear(); }

 private:
  double skin_ = 0;
  std::vector<int> start_, index_, reverse_start_, reverse_;
  std::vector<V3d> reference_;
};

template <class T>
void NeighborList::build(const std::vector<V3<T>>& x, const std::vector<T>& radius,
                         const std::vector<int>& cavity, const std::vector<int>& id,
                         CellGrid* grid) {
  const size_t n = x.size();
  grid->build(x, cavity);
  start_.assign(n + 1, 0);
  index_.clear();
  for (size_t i = 0; i < n; ++i) {
    if (grid->active(cavity[i])) {
      grid->for_each_near(cavity[i], x[i], [&](int j) {
        if (id[static_cast<size_t>(j)] <= id[i]) return;
        const double reach = static_cast<double>(radius[i] + radius[j]) + skin_;
        if (norm2(V3d(x[i]) - V3d(x[j])) < reach * reach) index_.push_back(j);
      });
    }
    start_[i + 1] = static_cast<int>(index_.size());
  }
  reverse_start_.assign(n + 1, 0);
  for (int j : index_) ++reverse_start_[static_cast<size_t>(j) + 1];
  for (size_t i = 0; i < n; ++i) reverse_start_[i + 1] += reverse_start_[i];
  reverse_.resize(index_.size());
  std::vector<int> cursor(reverse_start_.begin(), reverse_start_.end() - 1);
  for (size_t k = 0; k < index_.size(); ++k) reverse_[cursor[index_[k]]++] = static_cast<int>(k);
  reference_.resize(n);
  for (size_t i = 0; i < n; ++i) reference_[i] = V3d(x[i]);
}

template <class T>
bool NeighborList::stale(const std::vector<V3<T>>& x) const {
  if (!built()) return true;
  const double limit2 = 0.25 * skin_ * skin_;
  const size_t n = x.size();
  int moved = 0;
#pragma omp parallel for schedule(static) reduction(| : moved) if (n > 2048)
  for (size_t i = 0; i < n; ++i) moved |= norm2(V3d(x[i]) - reference_[i]) > limit2 ? 1 : 0;
  return moved != 0;
}

}  // namespace pdsim
