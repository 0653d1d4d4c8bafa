#pragma once
//! The summary statistics of a sweep's runs: per combination and metric, the number of runs,
//! mean, median, sample standard deviation, minimum, maximum and a Student-t 95 % interval of
//! the mean.

#include <cstddef>
#include <optional>
#include <vector>

namespace afm::sweep {

struct Summary {
  std::size_t n = 0;
  double mean = 0, median = 0, min = 0, max = 0;
  std::optional<double> sd;             //!< sample (n − 1) standard deviation; n ≥ 2
  std::optional<double> ciLow, ciHigh;  //!< mean ∓ t(0.975, n − 1) · sd / √n; n ≥ 2
};

//! The summary of `values` (n = 0: all zeros and no sd). Sums in the order given.
Summary summarize(std::vector<double> values);

//! The 0.975 quantile of Student's t distribution with `df` ≥ 1 degrees of freedom (12.706
//! for 1, 2.262 for 9, 2.093 for 19, → 1.96), good to 1e-4.
double tQuantile975(std::size_t df);

}  // namespace afm::sweep
