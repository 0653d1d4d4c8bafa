// Fuzzes the mission script parser (afm::mission::parseMission). A script that parses is
// written back with toScript() and must parse again to the same script: afm writes that
// form into every run directory, and a run must be repeatable from it.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "afm/core/Error.hpp"
#include "afm/mission/Mission.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::string script;
  try {
    const auto m = afm::mission::parseMission(text, "fuzz.msn");
    (void)m.unmodelledKeys();
    script = m.toScript();
  } catch (const afm::Error&) {
    return 0;
  }
  // Outside the try: a script afm wrote that it cannot read back is a finding.
  const auto again = afm::mission::parseMission(script, "fuzz.msn");
  if (again.toScript() != script) __builtin_trap();
  return 0;
}
