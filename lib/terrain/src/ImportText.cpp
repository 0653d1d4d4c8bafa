// Text soundings (XYZ, CSV): delimiter detection, header and column selection, and
// locale-independent number parsing with errors that name the file and line.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>

#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Memory.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/Option.hpp"
#include "afm/terrain/Import.hpp"

namespace afm::terrain {
namespace {

enum class Delimiter { Comma, Semicolon, Tab, Blank };

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

Delimiter detectDelimiter(std::string_view line) {
  if (line.find('\t') != std::string_view::npos) return Delimiter::Tab;
  if (line.find(';') != std::string_view::npos) return Delimiter::Semicolon;
  if (line.find(',') != std::string_view::npos) {
    // "1,5 2,5 3,5" is blank-separated with decimal commas, not comma-separated.
    std::size_t start = 0;
    while (start <= line.size()) {
      std::size_t end = line.find(',', start);
      std::string_view field =
          trim(line.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
      if (field.find_first_of(" \t") != std::string_view::npos) return Delimiter::Blank;
      if (end == std::string_view::npos) break;
      start = end + 1;
    }
    return Delimiter::Comma;
  }
  return Delimiter::Blank;
}

const char* delimiterName(Delimiter d) {
  switch (d) {
    case Delimiter::Comma:
      return "comma";
    case Delimiter::Semicolon:
      return "semicolon";
    case Delimiter::Tab:
      return "tab";
    case Delimiter::Blank:
      return "blank";
  }
  return "blank";
}

void split(std::string_view line, Delimiter d, std::vector<std::string_view>& out) {
  out.clear();
  if (d == Delimiter::Blank) {
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
      if (i >= line.size()) break;
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
      out.push_back(line.substr(i, j - i));
      i = j;
    }
    return;
  }
  const char c = d == Delimiter::Comma ? ',' : d == Delimiter::Semicolon ? ';' : '\t';
  std::size_t start = 0;
  for (;;) {
    std::size_t end = line.find(c, start);
    if (end == std::string_view::npos) {
      out.push_back(trim(line.substr(start)));
      break;
    }
    out.push_back(trim(line.substr(start, end - start)));
    start = end + 1;
  }
}

int findColumn(const std::vector<std::string>& header, std::initializer_list<const char*> names) {
  for (const char* n : names) {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == n) return static_cast<int>(i);
    }
  }
  return -1;
}

//! Whether `f` is a number, or would be one with '.' for ',' (a decimal comma).
bool numberLike(std::string_view f) {
  if (parseDouble(f)) return true;
  if (f.find(',') == std::string_view::npos) return false;
  std::string fixed(f);
  std::replace(fixed.begin(), fixed.end(), ',', '.');
  return parseDouble(fixed).has_value();
}

//! Whether the first non-comment line, split into `fields`, is data rather than a header.
bool dataLike(const std::vector<std::string_view>& fields, const std::optional<std::string>& columns) {
  std::vector<std::size_t> checked = {0, 1, 2};
  if (columns) {
    // Indices say where the numbers are; names need a header, which a line of numbers is not.
    std::vector<std::string_view> parts;
    split(*columns, Delimiter::Comma, parts);
    std::vector<std::size_t> indices;
    for (auto part : parts) {
      auto idx = parseInteger(part);
      if (!idx) {
        indices.clear();
        break;
      }
      if (*idx >= 1) indices.push_back(static_cast<std::size_t>(*idx - 1));
    }
    if (!indices.empty()) checked = indices;
  }
  bool any = false;
  for (std::size_t k : checked) {
    if (k >= fields.size()) continue;
    if (!numberLike(fields[k])) return false;
    any = true;
  }
  if (any) return true;
  // None of those columns exists on this line: data if it is all numbers (its length is the error).
  return !fields.empty() && std::all_of(fields.begin(), fields.end(), numberLike);
}

}  // namespace

bool isTextInput(const std::string& path) {
  auto dot = path.rfind('.');
  if (dot == std::string::npos) return false;
  const std::string ext = lower(path.substr(dot));
  return ext == ".xyz" || ext == ".csv" || ext == ".txt" || ext == ".tsv" || ext == ".dat";
}

RawPoints readTextPoints(const std::string& path, const ImportOptions& options) {
  return parseTextPoints(readTextFile(path), path, options);
}

RawPoints parseTextPoints(std::string_view text, const std::string& path, const ImportOptions& options) {
  RawPoints pts;
  {
    // Room for the points without reallocation (a line is rarely under 16 bytes), on
    // huge pages: a million soundings would otherwise fault 70 000 fresh pages.
    const std::size_t guess = text.size() / 16 + 16;
    for (auto* v : {&pts.x, &pts.y, &pts.depth}) {
      v->reserve(guess);
      adviseHugePages(v->data(), guess * sizeof(double));
    }
  }
  std::string crsText;
  std::size_t lineNo = 0;
  std::size_t pos = 0;
  bool sawData = false;
  bool decided = false;
  Delimiter delim = Delimiter::Blank;
  std::array<int, 3> col = {0, 1, 2};
  std::vector<std::string> header;
  std::vector<std::string_view> fields;
  std::uint64_t badLines = 0;
  std::uint64_t nonFinite = 0;
  std::string firstBad;
  const bool flip = options.zPositive == ZPositive::Up;
  const char* axisName[3] = {"x", "y", "z"};

  auto fail = [&](const std::string& msg) {
    if (!options.skipBadLines) throw ParseError(path + ":" + std::to_string(lineNo) + ": " + msg);
    if (firstBad.empty()) firstBad = path + ":" + std::to_string(lineNo) + ": " + msg;
    ++badLines;
  };

  auto decideColumns = [&](bool hasHeader) {
    if (options.columns) {
      std::vector<std::string_view> parts;
      split(*options.columns, Delimiter::Comma, parts);
      if (parts.size() != 3) {
        throw UsageError("value of " + option("columns") + " is '" + *options.columns +
                         "', but should name three columns x,y,z by header name or 1-based index");
      }
      for (int k = 0; k < 3; ++k) {
        auto idx = parseInteger(parts[static_cast<std::size_t>(k)]);
        if (idx) {
          // Bounded so that the column count computed from it cannot overflow an int.
          constexpr long long kMaxColumn = 100000;
          if (*idx < 1 || *idx > kMaxColumn) {
            throw UsageError("column index " + std::to_string(*idx) + " in " + option("columns") +
                             " should be from 1 to " + std::to_string(kMaxColumn));
          }
          col[static_cast<std::size_t>(k)] = static_cast<int>(*idx - 1);
        } else {
          const std::string name = lower(parts[static_cast<std::size_t>(k)]);
          auto it = std::find(header.begin(), header.end(), name);
          if (it == header.end()) {
            std::string names;
            for (const auto& h : header) names += (names.empty() ? "" : ", ") + h;
            throw UsageError(
                option("columns") + " names '" + std::string(parts[static_cast<std::size_t>(k)]) + "', but " + path +
                (header.empty() ? " has no header line; give 1-based indices" : " has the columns: " + names));
          }
          col[static_cast<std::size_t>(k)] = static_cast<int>(it - header.begin());
        }
      }
    } else if (hasHeader) {
      col[0] = findColumn(header, {"x", "easting", "east", "e", "lon", "long", "longitude"});
      col[1] = findColumn(header, {"y", "northing", "north", "n", "lat", "latitude"});
      col[2] = findColumn(header, {"z", "depth", "depth_m", "elevation", "elev", "height", "h"});
      for (int k = 0; k < 3; ++k) {
        if (col[static_cast<std::size_t>(k)] < 0) {
          std::string names;
          for (const auto& h : header) names += (names.empty() ? "" : ", ") + h;
          throw ParseError(path + ":" + std::to_string(lineNo) + ": no column of the header (" + names + ") is the " +
                           axisName[k] + " coordinate; choose the columns with " + option("columns") + " x,y,z");
        }
      }
    }
  };

  // A UTF-8 byte order mark (as spreadsheets write) is not part of the first header name.
  if (text.substr(0, 3) == "\xEF\xBB\xBF") pos = 3;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = trim(text.substr(pos, end - pos));
    pos = end + 1;
    ++lineNo;
    if (line.empty()) continue;
    if (line.front() == '#') {
      std::string_view c = trim(line.substr(1));
      if (!sawData && c.size() > 4 && lower(c.substr(0, 4)) == "crs:") crsText = std::string(trim(c.substr(4)));
      if (!sawData && c.size() > 7 && lower(c.substr(0, 7)) == "origin:") {
        std::string_view o = trim(c.substr(7));
        auto comma = o.find(',');
        auto ox = comma == std::string_view::npos ? std::nullopt : parseDouble(o.substr(0, comma));
        auto oy = comma == std::string_view::npos ? std::nullopt : parseDouble(o.substr(comma + 1));
        if (!ox || !oy) {
          throw ParseError(path + ":" + std::to_string(lineNo) + ": the '# origin:' line should give X,Y in metres");
        }
        pts.originHint = std::make_pair(*ox, *oy);
      }
      continue;
    }
    if (!decided) {
      delim = detectDelimiter(line);
      split(line, delim, fields);
      // The first line is data when the fields holding x, y and z (the first three, or those
      // --columns gives by index) look like numbers; further columns may hold text, such as a
      // sounding's kind. Otherwise it is a header. A number with a decimal comma, or a line
      // with fewer fields, is data too, so that its error names the real fault.
      const bool numeric = dataLike(fields, options.columns);
      decided = true;
      if (!numeric) {
        for (auto f : fields) header.push_back(lower(f));
        decideColumns(true);
        continue;
      }
      decideColumns(false);
    }
    sawData = true;
    split(line, delim, fields);
    const int need = std::max({col[0], col[1], col[2]}) + 1;
    if (static_cast<int>(fields.size()) < need) {
      fail("the line has " + std::to_string(fields.size()) + " " + delimiterName(delim) + "-separated column" +
           (fields.size() == 1 ? "" : "s") + ", but column " + std::to_string(need) + " is needed for x, y and z");
      continue;
    }
    double v[3];
    bool ok = true;
    for (int k = 0; k < 3 && ok; ++k) {
      std::string_view f = fields[static_cast<std::size_t>(col[static_cast<std::size_t>(k)])];
      auto d = parseDouble(f);
      if (!d) {
        std::string fixed(f);
        std::replace(fixed.begin(), fixed.end(), ',', '.');
        if (f.find(',') != std::string_view::npos && parseDouble(fixed)) {
          fail(std::string(axisName[k]) + " value '" + std::string(f) +
               "' has a decimal comma; afm reads numbers with a decimal point, whatever the locale");
        } else {
          fail(std::string(axisName[k]) + " value '" + std::string(f) + "' is not a number");
        }
        ok = false;
        break;
      }
      if (!std::isfinite(*d)) {
        if (!options.skipBadLines) {
          throw ParseError(path + ":" + std::to_string(lineNo) + ": " + axisName[k] + " value '" + std::string(f) +
                           "' is not a finite number; remove the line or use " + option("skip_bad_lines"));
        }
        ++nonFinite;
        ok = false;
        break;
      }
      v[k] = *d;
    }
    if (!ok) continue;
    pts.x.push_back(v[0]);
    pts.y.push_back(v[1]);
    pts.depth.push_back(flip ? -v[2] : v[2]);
  }
  if (pts.x.empty()) {
    throw ParseError(path + " holds no points" +
                     (badLines + nonFinite > 0 ? " (every data line was skipped as malformed)" : "") +
                     "; give a file with one x, y, z point a line");
  }
  if (!crsText.empty()) {
    pts.crs = geo::Crs::fromUserText(crsText, path + " ('# crs:' line)");
  } else if (options.sourceSrs) {
    pts.crs = geo::Crs::fromUserText(*options.sourceSrs, option("source_srs"));
  }
  pts.info = {{"path", path},
              {"format", "text"},
              {"delimiter", delimiterName(delim)},
              {"columns", {col[0] + 1, col[1] + 1, col[2] + 1}},
              {"points", pts.x.size()},
              {"rejected", {{"malformed_lines", badLines}, {"non_finite", nonFinite}}},
              {"z_positive", flip ? "up" : "down"}};
  if (!firstBad.empty()) pts.info["first_rejected"] = firstBad;
  return pts;
}

}  // namespace afm::terrain
