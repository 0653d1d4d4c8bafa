// The lines of a text read whole into memory, one at a time, for lib/io's CSV readers.
#pragma once

#include <cstddef>
#include <string_view>

#include "afm/core/Numbers.hpp"

namespace afm::io::detail {

// Walks `text` line by line: each line without its '\n' or a '\r' before it (a CRLF file reads
// as an LF one), numbered from 1. A last line without a '\n' is still a line; a text that ends
// with '\n' has no empty line after it. The text must outlive the cursor.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text) : text_(text) {}

  // The next line into `line`, or false at the end of the text.
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end + 1;
    ++lineNo_;
    return true;
  }

  // The next line with more than white space in it, skipping blank ones, or false at the end.
  bool nextNonBlank(std::string_view& line) {
    while (next(line)) {
      if (!trim(line).empty()) return true;
    }
    return false;
  }

  // The number of the line `next` gave last (0 before the first).
  std::size_t lineNo() const { return lineNo_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t lineNo_ = 0;
};

}  // namespace afm::io::detail
