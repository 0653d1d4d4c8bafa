// Fuzzes the unit parser (afm::parseUnit, afm::convert) and the locale-independent number
// parsers it is used with (afm::parseDouble, afm::parseInteger). The input is "UNIT|UNIT|NUMBER".
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/Units.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto bar1 = text.find('|');
  const std::string_view a = text.substr(0, bar1);
  const std::string_view rest = bar1 == std::string_view::npos ? std::string_view{} : text.substr(bar1 + 1);
  const auto bar2 = rest.find('|');
  const std::string_view b = rest.substr(0, bar2);
  const std::string_view num = bar2 == std::string_view::npos ? std::string_view{} : rest.substr(bar2 + 1);
  try {
    const auto from = afm::parseUnit(a);
    const auto to = afm::parseUnit(b);
    const auto value = afm::parseDouble(num);
    (void)afm::parseInteger(num);
    (void)afm::trim(text);
    if (from) {
      // A known unit converts to itself unchanged and names its dimension.
      if (afm::convert(1.0, *from, *from) != 1.0) __builtin_trap();
      if (afm::dimensionName(from->dimension) == nullptr) __builtin_trap();
    }
    if (from && to && value) (void)afm::convert(*value, *from, *to);
    if (value && std::isfinite(*value)) {
      (void)afm::wrapPi(*value);
      (void)afm::wrapTwoPi(*value);
      // afm writes numbers with formatDouble and must read back the same double.
      if (afm::parseDouble(afm::formatDouble(*value)) != *value) __builtin_trap();
    }
  } catch (const afm::Error&) {
  }
  return 0;
}
