#include <algorithm>

#include "afm/behavior/Behavior.hpp"

namespace afm::behavior {

Arbiter::Arbiter(std::vector<std::unique_ptr<Behavior>> behaviors, double initialHeadingRad, double initialDepthM,
                 double initialSpeedMps)
    : behaviors_(std::move(behaviors)) {
  std::stable_sort(behaviors_.begin(), behaviors_.end(),
                   [](const auto& a, const auto& b) { return a->priority() < b->priority(); });
  last_.headingRad = initialHeadingRad;
  last_.depthM = initialDepthM;
  last_.speedMps = initialSpeedMps;
}

Decision Arbiter::step(const Perception& p, std::vector<Event>& events) {
  Decision d = last_;
  d.headingOwner = d.depthOwner = d.speedOwner = -1;
  d.endMission = false;
  // Every behavior steps every time (so its state follows the mission), from the
  // highest priority down; the first to ask for a channel gets it.
  for (std::size_t i = 0; i < behaviors_.size(); ++i) {
    Behavior& b = *behaviors_[i];
    if (b.endsMission(p)) d.endMission = true;
    const Request r = b.step(p, events);
    const int idx = static_cast<int>(i);
    if (r.headingRad && d.headingOwner < 0) {
      d.headingRad = *r.headingRad;
      d.headingOwner = idx;
    }
    if (r.depthM && d.depthOwner < 0) {
      d.depthM = *r.depthM;
      d.depthOwner = idx;
    }
    if (r.speedMps && d.speedOwner < 0) {
      d.speedMps = *r.speedMps;
      d.speedOwner = idx;
    }
  }
  last_ = d;
  return d;
}

}  // namespace afm::behavior
