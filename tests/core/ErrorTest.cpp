#include "afm/core/Error.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <string_view>

#include "afm/core/Option.hpp"

namespace afm {
namespace {

template <class E>
void expectCategory(ExitCode code, int value) {
  const E e("what went wrong");
  EXPECT_EQ(e.code(), code);
  EXPECT_EQ(static_cast<int>(e.code()), value);
  EXPECT_STREQ(e.what(), "what went wrong");
  // Every afm error is caught as afm::Error (and as std::runtime_error) with its code kept.
  try {
    throw E("thrown");
  } catch (const Error& caught) {
    EXPECT_EQ(caught.code(), code);
    EXPECT_STREQ(caught.what(), "thrown");
  }
  EXPECT_THROW(throw E("x"), std::runtime_error);
}

TEST(Error, ExitCodesHaveTheirDocumentedValues) {
  EXPECT_EQ(static_cast<int>(ExitCode::Ok), 0);
  EXPECT_EQ(static_cast<int>(ExitCode::No), 1);
  EXPECT_EQ(static_cast<int>(ExitCode::Usage), 2);
  EXPECT_EQ(static_cast<int>(ExitCode::Io), 3);
  EXPECT_EQ(static_cast<int>(ExitCode::Parse), 4);
  EXPECT_EQ(static_cast<int>(ExitCode::Crs), 5);
  EXPECT_EQ(static_cast<int>(ExitCode::Geometry), 6);
  EXPECT_EQ(static_cast<int>(ExitCode::Simulation), 7);
  EXPECT_EQ(static_cast<int>(ExitCode::Internal), 10);
}

TEST(Error, EachSubclassCarriesItsExitCode) {
  expectCategory<UsageError>(ExitCode::Usage, 2);
  expectCategory<IoError>(ExitCode::Io, 3);
  expectCategory<ParseError>(ExitCode::Parse, 4);
  expectCategory<CrsError>(ExitCode::Crs, 5);
  expectCategory<GeometryError>(ExitCode::Geometry, 6);
  expectCategory<SimulationError>(ExitCode::Simulation, 7);
}

TEST(Error, ThePlainErrorIsAnInternalErrorUnlessToldOtherwise) {
  const Error bug("a bug");
  EXPECT_EQ(bug.code(), ExitCode::Internal);
  EXPECT_EQ(static_cast<int>(bug.code()), 10);
  const Error no("threshold failed", ExitCode::No);
  EXPECT_EQ(no.code(), ExitCode::No);
  EXPECT_STREQ(no.what(), "threshold failed");
}

TEST(Option, AMessageNamesAnOptionByItsKeyUnlessAProgramSpellsIt) {
  const std::string marked =
      "value of " + option("band") + " is 4; give " + option("source_srs") + " or " + option("override") + " 'x=1'";
  // Without a spelling (a library caller, a sweep file): the keys.
  EXPECT_EQ(renderOptions(marked), "value of band is 4; give source_srs or override 'x=1'");
  // A program's own spelling, and the key for an option it does not have.
  const OptionSpelling cli = [](std::string_view key) -> std::optional<std::string> {
    if (key == "band") return std::string("--band");
    if (key == "source_srs") return std::string("--s-srs");
    return std::nullopt;
  };
  EXPECT_EQ(renderOptions(marked, cli), "value of --band is 4; give --s-srs or override 'x=1'");
  // Text without marks, and an unclosed mark, are left as they are.
  EXPECT_EQ(renderOptions("no option here", cli), "no option here");
  EXPECT_EQ(renderOptions(std::string("a ") + kOptionOpen + "band", cli), std::string("a ") + kOptionOpen + "band");
}

TEST(Option, AnErrorGivesItsMessageByKeyAndKeepsTheMarksForTheProgram) {
  const UsageError e("value of " + option("band") + " is 4");
  EXPECT_STREQ(e.what(), "value of band is 4");
  EXPECT_EQ(e.marked(), "value of " + option("band") + " is 4");
  // An error composed from another keeps its marks; a std::exception gives its what().
  const ParseError wrapped("s.sweep:2: " + markedMessage(e));
  EXPECT_EQ(renderOptions(wrapped.marked(), [](std::string_view) { return std::optional<std::string>("--band"); }),
            "s.sweep:2: value of --band is 4");
  EXPECT_EQ(markedMessage(std::runtime_error("plain")), "plain");
}

}  // namespace
}  // namespace afm
