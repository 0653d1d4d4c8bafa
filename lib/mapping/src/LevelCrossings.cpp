#include "afm/mapping/LevelCrossings.hpp"

#include <cmath>

namespace afm::mapping {

Crossing LevelCrossings::between(const CrossingSample& s, double depthA, double depthB) const {
  const double f = (p_.levelM - depthA) / (depthB - depthA);
  Crossing c;
  c.t = prevT_ + f * (s.t - prevT_);
  c.sampleT = s.t;
  c.north = prevN_ + f * (s.north - prevN_);
  c.east = prevE_ + f * (s.east - prevE_);
  c.toDeep = deepOf(depthB, p_.levelM);
  c.headingRad = s.headingRad;
  c.sample = prevIndex_;
  return c;
}

bool LevelCrossings::noReturn(double n, double e) {
  return noReturnAt(prevDepth_ ? std::hypot(n - prevN_, e - prevE_) : 0.0);
}

bool LevelCrossings::noReturnAt(double distanceM) {
  if (prevDepth_ && bridgeable_ && !(distanceM <= p_.maxBridgeM)) {
    // The chain ends: no crossing in this gap can be placed.
    if (p_.settleAfterLongGap) {
      bridgeable_ = false;
    } else {
      prevDepth_.reset();
    }
    side_.reset();
    lastCross_.reset();
    firstCross_.reset();
  }
  crossing_.reset();
  const bool begins = !inGap_;
  inGap_ = true;
  return begins;
}

LevelCrossings::Result LevelCrossings::sample(const CrossingSample& s) {
  const double level = p_.levelM, d = s.filteredM;
  const std::size_t index = samples_++;
  crossing_.reset();
  if (inGap_ && prevDepth_ && std::isfinite(s.rawM) && deepOf(s.rawM, level) != deepOf(*prevDepth_, level)) {
    // The level was crossed in the gap: between the last filtered depth and this return when
    // the gap was short enough to bridge, nowhere known otherwise. The next sample starts
    // afresh once the filter has settled on the new side.
    if (bridgeable_) crossing_ = between(s, *prevDepth_, s.rawM);
    side_ = deepOf(s.rawM, level);
    settleDeep_ = side_;
    lastCross_.reset();
    firstCross_.reset();
    prevDepth_.reset();
    inGap_ = false;
    bridgeable_ = true;
    return crossing_ ? Result::GapCrossing : Result::Settling;
  }
  const bool bridged = !inGap_ || bridgeable_;
  inGap_ = false;
  bridgeable_ = true;
  if (settleDeep_) {
    if (deepOf(d, level) != *settleDeep_) return Result::Settling;
    settleDeep_.reset();
  }
  if (prevDepth_ && bridged && deepOf(*prevDepth_, level) != deepOf(d, level) &&
      std::hypot(s.north - prevN_, s.east - prevE_) <= p_.maxPairM) {
    lastCross_ = between(s, *prevDepth_, d);
    if (!firstCross_) firstCross_ = lastCross_;
  }
  const std::optional<bool> firm = d >= level + p_.hysteresisM  ? std::optional<bool>(true)
                                   : d < level - p_.hysteresisM ? std::optional<bool>(false)
                                                                : std::nullopt;
  if (firm) {
    if (side_ && *side_ != *firm && lastCross_ && lastCross_->toDeep == *firm) {
      crossing_ = lastCross_;
      crossing_->north = 0.5 * (firstCross_->north + lastCross_->north);
      crossing_->east = 0.5 * (firstCross_->east + lastCross_->east);
    }
    side_ = firm;
    lastCross_.reset();
    firstCross_.reset();
  }
  keep(s, index);
  return Result::Depth;
}

void LevelCrossings::keep(const CrossingSample& s, std::size_t index) {
  prevDepth_ = s.filteredM;
  prevT_ = s.t;
  prevN_ = s.north;
  prevE_ = s.east;
  prevIndex_ = index;
}

}  // namespace afm::mapping
