#pragma once
//! Seeded random streams. One seed per run; each noise source takes its own stream derived
//! from the seed and the source's name, so enabling one source never shifts another. The
//! generators and distributions are afm's own, so results are the same on every platform.

#include <cstdint>
#include <string_view>

namespace afm {

//! xoshiro256** seeded through splitmix64.
class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed);
  //! The stream for noise source `name` of the run seeded with `seed`.
  static RandomStream derive(std::uint64_t seed, std::string_view name);

  std::uint64_t next();
  //! Uniform in [0, 1).
  double uniform();
  //! Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  //! Standard normal (Marsaglia polar method).
  double normal();
  double normal(double mean, double sigma) { return mean + sigma * normal(); }

 private:
  std::uint64_t s_[4];
  double spare_ = 0;
  bool hasSpare_ = false;
};

}  // namespace afm
