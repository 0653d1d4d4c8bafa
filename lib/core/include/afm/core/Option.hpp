#pragma once
//! Options named in messages. The library does not know how a program spells its options
//! (the afm binary's `--band`, a sweep file's key, a keyword argument), so a message names an
//! option by its key, the option's name in snake_case ("band", "source_srs", "override"),
//! marked with option(). A program renders the marks its own way with renderOptions: the
//! afm binary as its flags, anything else by the keys (afm::Error::what() gives that).
//!
//!   throw UsageError("value of " + option("band") + " is 4, but d.tif has 1 band");
//!   // what():                     "value of band is 4, but d.tif has 1 band"
//!   // afm import (its spelling):  "value of --band is 4, but d.tif has 1 band"
//!
//! A mark is the key between two control characters that no message holds otherwise.

#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace afm {

inline constexpr char kOptionOpen = '\x1e';
inline constexpr char kOptionClose = '\x1f';

//! The mark of the option `key` (lower case, digits and '_'), to compose into a message.
inline std::string option(std::string_view key) {
  std::string s;
  s.reserve(key.size() + 2);
  s += kOptionOpen;
  s += key;
  s += kOptionClose;
  return s;
}

//! A program's spelling of the option `key`, or nullopt for one it does not have (which is
//! then named by its key).
using OptionSpelling = std::function<std::optional<std::string>(std::string_view key)>;

//! `text` with each option mark replaced by `spell`'s spelling of its key, or by the key itself
//! (when `spell` is empty or has none for it).
inline std::string renderOptions(std::string_view text, const OptionSpelling& spell = {}) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t open = text.find(kOptionOpen, i);
    const std::size_t close = open == std::string_view::npos ? open : text.find(kOptionClose, open + 1);
    if (close == std::string_view::npos) {
      out.append(text.substr(i));
      break;
    }
    out.append(text.substr(i, open - i));
    const std::string_view key = text.substr(open + 1, close - open - 1);
    std::optional<std::string> spelt;
    if (spell) spelt = spell(key);
    out.append(spelt ? std::string_view(*spelt) : key);
    i = close + 1;
  }
  return out;
}

}  // namespace afm
