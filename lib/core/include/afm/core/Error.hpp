#pragma once
//! afm's error hierarchy. The library throws these and never prints or exits; the afm
//! binary catches them once and maps each category to the exit code of docs/errors.md.
//! A message names options by their keys (afm/core/Option.hpp), never by a program's flags.

#include <exception>
#include <stdexcept>
#include <string>

#include "afm/core/Option.hpp"

namespace afm {

//! Exit codes of the afm binary, one per error category (docs/errors.md).
enum class ExitCode : int {
  Ok = 0,
  No = 1,          //!< the command worked and its answer is "no" (a threshold failed)
  Usage = 2,       //!< bad command line
  Io = 3,          //!< a file could not be opened, read or written
  Parse = 4,       //!< the contents of an input file are malformed
  Crs = 5,         //!< a coordinate reference system is missing, unknown or cannot be transformed
  Geometry = 6,    //!< the data admit no valid result (collinear points, a level outside the data)
  Simulation = 7,  //!< a mission cannot be run as given
  Internal = 10,   //!< a bug in afm: please report it
};

//! Base of every error afm throws; what() is one sentence for the user, naming each option
//! by its key. The message may mark options with afm::option(); marked() keeps the marks, for
//! a program to render in its own spelling (renderOptions).
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message, ExitCode code = ExitCode::Internal)
      : std::runtime_error(renderOptions(message)), marked_(message), code_(code) {}
  [[nodiscard]] ExitCode code() const noexcept { return code_; }
  //! The message with its option marks.
  [[nodiscard]] const std::string& marked() const noexcept { return marked_; }

 private:
  std::string marked_;
  ExitCode code_;
};

//! The message of `e` with its option marks (an afm::Error's marked()), to compose into
//! another error's message: what() would name the options by their keys for good.
inline std::string markedMessage(const std::exception& e) {
  if (const auto* a = dynamic_cast<const Error*>(&e)) return a->marked();
  return e.what();
}

//! A command line that cannot be honoured.
class UsageError : public Error {
 public:
  explicit UsageError(const std::string& m) : Error(m, ExitCode::Usage) {}
};

//! A file that cannot be opened, read or written.
class IoError : public Error {
 public:
  explicit IoError(const std::string& m) : Error(m, ExitCode::Io) {}
};

//! Malformed contents of an input file (the message names file and line or key).
class ParseError : public Error {
 public:
  explicit ParseError(const std::string& m) : Error(m, ExitCode::Parse) {}
};

//! A missing, unknown or untransformable coordinate reference system.
class CrsError : public Error {
 public:
  explicit CrsError(const std::string& m) : Error(m, ExitCode::Crs) {}
};

//! Data that admit no valid geometric result.
class GeometryError : public Error {
 public:
  explicit GeometryError(const std::string& m) : Error(m, ExitCode::Geometry) {}
};

//! A mission that cannot be simulated as given.
class SimulationError : public Error {
 public:
  explicit SimulationError(const std::string& m) : Error(m, ExitCode::Simulation) {}
};

}  // namespace afm
