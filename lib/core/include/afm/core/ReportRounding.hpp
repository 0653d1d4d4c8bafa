#pragma once
//! One rounding rule for every JSON report and summary afm writes: a length, distance or
//! depth (any number under a key ending in "_m", arrays under such a key included) is
//! given to the millimetre.

#include <nlohmann/json.hpp>
#include <string>

#include "afm/core/Numbers.hpp"

namespace afm {

namespace detail {
inline void roundAllToMillimetres(nlohmann::json& j) {
  if (j.is_number_float()) {
    j = roundDecimals(j.get<double>(), 3);
  } else if (j.is_array() || j.is_object()) {
    for (auto& v : j) roundAllToMillimetres(v);
  }
}
}  // namespace detail

//! Rounds every number under a key ending in "_m" to three decimals, in place.
inline void roundLengths(nlohmann::json& report) {
  if (report.is_array()) {
    for (auto& v : report) roundLengths(v);
    return;
  }
  if (!report.is_object()) return;
  for (auto it = report.begin(); it != report.end(); ++it) {
    const std::string& k = it.key();
    if (k.size() >= 2 && k.compare(k.size() - 2, 2, "_m") == 0) {
      detail::roundAllToMillimetres(it.value());
    } else {
      roundLengths(it.value());
    }
  }
}

}  // namespace afm
