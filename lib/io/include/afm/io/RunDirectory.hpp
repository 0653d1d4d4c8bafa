#pragma once
//! Reading back a run directory written by `afm simulate` (docs/formats.md, "Run
//! directory"): its summary, its local frame and its CSV tables. Every product command
//! (contour, export, plot, metrics) starts here.

#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "afm/geo/Crs.hpp"
#include "afm/io/RunModel.hpp"

namespace afm::io {

//! A CSV table read whole: one header line, then rows of the same number of fields.
//! Numeric columns hold doubles (an empty field is NaN); the columns named as text when
//! reading hold strings.
class CsvTable {
 public:
  //! Number of data rows.
  [[nodiscard]] std::size_t rows() const noexcept { return rows_; }
  //! The header, in file order.
  [[nodiscard]] const std::vector<std::string>& columns() const noexcept { return header_; }
  [[nodiscard]] bool has(const std::string& column) const { return index_.count(column) != 0; }
  //! A numeric column; throws afm::ParseError naming the file when it is absent.
  [[nodiscard]] const std::vector<double>& numbers(const std::string& column) const;
  //! A text column; throws afm::ParseError naming the file when it is absent or was not read as text.
  [[nodiscard]] const std::vector<std::string>& text(const std::string& column) const;
  //! The file it came from.
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
  //! The file's line of data row `row` (the header is line 1; blank lines count).
  [[nodiscard]] std::size_t line(std::size_t row) const { return lines_.at(row); }

 private:
  friend struct CsvReader;
  std::filesystem::path path_;
  std::vector<std::string> header_;
  std::map<std::string, std::size_t> index_;
  std::map<std::string, std::vector<double>> numbers_;
  std::map<std::string, std::vector<std::string>> text_;
  std::size_t rows_ = 0;
  std::vector<std::size_t> lines_;
};

//! Reads a comma-separated table with a header line. Columns in `textColumns` are kept as
//! strings, every other column is parsed as numbers ('.' as the decimal point whatever the
//! locale; an empty field is NaN). Throws afm::IoError when the file cannot be read, and
//! afm::ParseError naming file and line for a row with the wrong number of fields or a
//! field that is not a number, or naming the column when one of `required` is missing.
CsvTable readCsvTable(const std::filesystem::path& path, const std::set<std::string>& textColumns = {},
                      const std::vector<std::string>& required = {});

//! As readCsvTable, but only the columns of `numericColumns` are read as numbers; every
//! other column is kept as text, so a file may carry labels or notes beside them.
CsvTable readCsvNumbers(const std::filesystem::path& path, const std::set<std::string>& numericColumns,
                        const std::vector<std::string>& required = {});

//! One row of a fixes file: its time, the two position columns asked for, its 1σ and kind.
struct FixRow {
  double t = 0;
  double a = 0;  //!< the first position column (north, lon or x)
  double b = 0;  //!< the second (east, lat or y)
  double sigmaM = 0;
  std::string kind;      //!< the `kind` column, or "fix"
  std::size_t line = 0;  //!< the file's line, for messages
};

//! A fixes CSV (docs/formats.md): `t`, the position columns `a` and `b`, `sigma_m` and an
//! optional `kind`. Every other column is text and ignored, so a run's own fixes.csv is
//! such a file; with a `status` column, a row whose status is not `ok` is left out. Throws
//! afm::ParseError naming the file and line for a value that is empty, not finite, or a
//! σ that is not above 0.
std::vector<FixRow> readFixRows(const std::filesystem::path& path, const std::string& a, const std::string& b);

//! One row of a tide file: the height of the water above the chart datum at a time.
struct TideRow {
  double t = 0;        //!< s, on the vehicle log's clock
  double heightM = 0;  //!< the water surface above the chart datum (m, positive up)
};

//! A tide CSV (docs/formats.md, "Tide"): `t` and `height_m`; every other column is text and
//! ignored, so a tide gauge's export with its own columns beside them is such a file. Throws
//! afm::ParseError naming the file and line for a missing column, a value that is empty or
//! not finite, or a time not later than the row before, and naming the file for fewer than
//! two rows.
std::vector<TideRow> readTideRows(const std::filesystem::path& path);

//! A run directory opened for reading: summary.json parsed, the frame rebuilt from it.
struct RunDirectory {
  std::filesystem::path dir;
  nlohmann::json summary;  //!< summary.json as written
  geo::LocalFrame frame;   //!< the map CRS and origin: X = origin.x + east, Y = origin.y + north
  std::string missionName;

  //! `dir / name`, after checking that the file exists; throws afm::IoError naming the run
  //! directory and the file otherwise ("… has no pings.csv; is it a complete run of afm simulate?").
  [[nodiscard]] std::filesystem::path file(const std::string& name) const;
  //! Whether the run has maps (a trench_finder run, or maps rebuilt for it).
  [[nodiscard]] bool hasMaps() const { return summary.contains("mapping"); }
  //! track.csv (the `state` column as text), pings.csv (`status` as text), fixes.csv
  //! (`kind` and `status` as text), with their documented columns required.
  [[nodiscard]] CsvTable track() const;
  [[nodiscard]] CsvTable pings() const;
  [[nodiscard]] CsvTable fixes() const;
  //! track.csv, pings.csv and fixes.csv as records, in file order, for a command that reads a
  //! run and writes it again (afm correct-nav). The columns track(), pings() and fixes()
  //! require are required; a later column an older run leaves out reads as NaN (false for
  //! `grounded`, 0 for `beacons`). Throws as track(), pings() and fixes().
  [[nodiscard]] std::vector<TrackRecord> trackRecords() const;
  [[nodiscard]] std::vector<PingRecord> pingRecords() const;
  [[nodiscard]] std::vector<FixRecord> fixRecords() const;
  //! events.jsonl as records, in file order; blank lines are skipped. Throws IoError when it
  //! is missing, ParseError naming the file and line for a line that is not a JSON object with
  //! a numeric time `t` (a missing `source`, `kind` or `detail` reads as empty).
  [[nodiscard]] std::vector<EventRecord> events() const;
  //! cells.csv as records, in file order; a column other than row and col that the file
  //! leaves out reads as NaN (0 for the counts). Throws IoError when it is missing, ParseError
  //! naming the file and line for a missing row or col column, a field that is not a number,
  //! or a row, column or count that is not a whole number.
  [[nodiscard]] std::vector<CellRecord> cells() const;
  //! The behaviors of the run's mission.msn (readRunBehaviors); nullopt when the run has none.
  [[nodiscard]] std::optional<std::vector<RunBehavior>> missionBehaviors() const;
  //! Whether the run was made from a vehicle's log (afm import-log): it has no truth.
  [[nodiscard]] bool isImportedLog() const { return importedLog(summary).has_value(); }
  //! The level of the run's feature (summary.json metrics.feature.level_m), when it has one.
  [[nodiscard]] std::optional<double> featureLevelM() const { return featureLevel(summary); }
  //! How the run's feature was judged (summary.json metrics.feature.mode), when it says.
  [[nodiscard]] std::optional<std::string> featureModeName() const { return featureMode(summary); }
};

//! Opens `dir`. Throws afm::IoError when it is not a directory or has no summary.json,
//! afm::ParseError naming summary.json and the key when the summary is not JSON or lacks
//! the frame, afm::CrsError when its CRS cannot be read.
RunDirectory openRunDirectory(const std::filesystem::path& dir);

}  // namespace afm::io
