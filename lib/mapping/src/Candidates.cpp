#include "afm/mapping/Candidates.hpp"

#include <string>

#include "afm/core/Error.hpp"

namespace afm::mapping {

CandidateSet::CandidateSet(const GridMaps& maps, int adjacencyRadius)
    : maps_(maps),
      radius_(adjacencyRadius),
      member_(maps.spec().cellCount(), 0),
      excluded_(maps.spec().cellCount(), 0) {
  if (adjacencyRadius != 1 && adjacencyRadius != 2) {
    throw UsageError("the waypoint adjacency radius must be 1 or 2 cells, not " + std::to_string(adjacencyRadius));
  }
}

void CandidateSet::onFeature(Cell f) {
  const GridSpec& spec = maps_.spec();
  for (int dr = -radius_; dr <= radius_; ++dr) {
    for (int dc = -radius_; dc <= radius_; ++dc) {
      const Cell c{f.row + dr, f.col + dc};
      if (!spec.contains(c)) continue;
      const auto i = static_cast<std::size_t>(spec.index(c));
      if (member_[i] != 0 || excluded_[i] != 0 || maps_.visited(c)) continue;
      member_[i] = 1;
      cells_.insert(c);
      ++version_;
    }
  }
}

void CandidateSet::remove(Cell c) {
  const auto i = static_cast<std::size_t>(maps_.spec().index(c));
  if (member_[i] == 0) return;
  member_[i] = 0;
  cells_.erase(c);
  ++version_;
}

void CandidateSet::onVisit(Cell c) {
  if (maps_.spec().contains(c)) remove(c);
}

void CandidateSet::exclude(Cell c) {
  if (!maps_.spec().contains(c)) return;
  remove(c);
  excluded_[static_cast<std::size_t>(maps_.spec().index(c))] = 1;
}

void CandidateSet::rebuild() {
  const GridSpec& spec = maps_.spec();
  const std::set<Cell> before = cells_;
  std::fill(member_.begin(), member_.end(), 0);
  cells_.clear();
  for (int r = 0; r < spec.rows; ++r) {
    for (int c = 0; c < spec.cols; ++c) {
      if (maps_.isFeature({r, c})) onFeature({r, c});
    }
  }
  if (cells_ != before) ++version_;
}

bool CandidateSet::contains(Cell c) const {
  return maps_.spec().contains(c) && member_[static_cast<std::size_t>(maps_.spec().index(c))] != 0;
}

bool CandidateSet::excluded(Cell c) const {
  return maps_.spec().contains(c) && excluded_[static_cast<std::size_t>(maps_.spec().index(c))] != 0;
}

}  // namespace afm::mapping
