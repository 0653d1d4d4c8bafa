#include "afm/core/Error.hpp"

#include <gtest/gtest.h>

#include <string>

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

}  // namespace
}  // namespace afm
