#include "afm/terrain/TinFile.hpp"

#include <gtest/gtest.h>

#include <zlib.h>
#include <cmath>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include "TerrainTestData.hpp"
#include "TestSupport.hpp"
#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/geo/Crs.hpp"
#include "afm/terrain/TinBuilder.hpp"

namespace afm::terrain {
namespace {

namespace fs = std::filesystem;
using afm::test::ScratchDir;

// A TIN with every part filled in: a CRS, an origin with fractions, masks of every kind and
// metadata with non-ASCII text and a NUL byte.
Tin fullTin() {
  Tin tin = triangulate(
      test::jitteredGrid(0, 30, 0, 40, 2.5, 0.35, 21, [](double n, double e) { return 3.0 + 0.1 * n + 0.01 * e * e; }),
      DuplicateRule::Shoalest);
  tin.frame.crs = geo::Crs::fromUserText("EPSG:32619", "the test CRS");
  tin.frame.originX = 327600.125;
  tin.frame.originY = 4690400.0625;
  for (std::size_t t = 0; t < tin.mask.size(); t += 7) tin.mask[t] = kMaskLongEdge;
  for (std::size_t t = 3; t < tin.mask.size(); t += 11) tin.mask[t] |= kMaskOutsideClip | kMaskExcluded;
  tin.metadata = std::string("{\"source\":\"Charles River, Bostón\",\"nul\":\"") + '\0' + "\"}";
  return tin;
}

void expectSame(const Tin& a, const Tin& b) {
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) {
    ASSERT_EQ(std::memcmp(&a.vertices[i], &b.vertices[i], sizeof(Vertex)), 0) << "vertex " << i;
  }
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.neighbors, b.neighbors);
  EXPECT_EQ(a.mask, b.mask);
  EXPECT_EQ(a.metadata, b.metadata);
  EXPECT_EQ(a.frame.originX, b.frame.originX);
  EXPECT_EQ(a.frame.originY, b.frame.originY);
  EXPECT_EQ(a.frame.crs.wkt(), b.frame.crs.wkt());
  EXPECT_EQ(a.frame.crs.name(), b.frame.crs.name());
  EXPECT_EQ(a.frame.crs.authorityCode(), b.frame.crs.authorityCode());
  EXPECT_EQ(a.frame.crs.isProjected(), b.frame.crs.isProjected());
}

std::string bytesOf(const fs::path& p) {
  return readFile(p);
}

void writeBytes(const fs::path& p, const std::string& bytes) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(f) << p;
}

// Overwrites one byte in place (truncating and rewriting a file is slow on some file systems).
void patchByte(const fs::path& p, std::size_t at, char value) {
  std::fstream f(p, std::ios::binary | std::ios::in | std::ios::out);
  f.seekp(static_cast<std::streamoff>(at));
  f.put(value);
  ASSERT_TRUE(f) << p;
}

// readTin throws E whose message names the file (and contains `words`, when given).
template <class E>
void expectReadFails(const fs::path& p, const std::string& words = "") {
  try {
    (void)readTin(p);
    ADD_FAILURE() << "reading " << p << " did not throw";
  } catch (const E& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(p.string()), std::string::npos) << m;
    if (!words.empty()) {
      EXPECT_NE(m.find(words), std::string::npos) << m;
    }
  } catch (const std::exception& e) {
    ADD_FAILURE() << "reading " << p << " threw the wrong error: " << e.what();
  }
}

TEST(TinFile, RoundTripIsExact) {
  ScratchDir dir;
  const Tin tin = fullTin();
  ASSERT_FALSE(tin.frame.crs.empty());
  ASSERT_GT(tin.maskedCount(), 0U);
  const fs::path p = dir / "basin.afmtin";
  writeTin(p, tin);
  EXPECT_EQ(dir.files(), std::vector<std::string>{"basin.afmtin"});  // no temporary left
  const Tin back = readTin(p);
  expectSame(tin, back);
  EXPECT_EQ(back.frame.crs.authorityCode(), "EPSG:32619");
  // The size is exactly the documented layout: header, WKT, metadata, arrays, CRC.
  const std::uint64_t expected =
      64 + tin.frame.crs.wkt().size() + tin.metadata.size() + 24 * tin.vertices.size() + 25 * tin.triangles.size() + 4;
  EXPECT_EQ(fs::file_size(p), expected);
  // Writing what was read gives the same bytes.
  writeTin(dir / "again.afmtin", back);
  EXPECT_EQ(bytesOf(p), bytesOf(dir / "again.afmtin"));
}

TEST(TinFile, RoundTripWithoutCrsOrMetadata) {
  ScratchDir dir;
  Tin tin = triangulate({{0, 0, 1}, {0, 1, 2}, {1, 0, 3}, {1, 1, 4.5}}, DuplicateRule::Shoalest);
  const fs::path p = dir / "plain.afmtin";
  writeTin(p, tin);
  const Tin back = readTin(p);
  expectSame(tin, back);
  EXPECT_TRUE(back.frame.crs.empty());
  EXPECT_TRUE(back.metadata.empty());
}

TEST(TinFile, WriteReplacesAnExistingFile) {
  ScratchDir dir;
  const fs::path p = dir / "t.afmtin";
  writeTin(p, fullTin());
  const Tin small = triangulate({{0, 0, 1}, {0, 1, 2}, {1, 0, 3}}, DuplicateRule::Shoalest);
  writeTin(p, small);
  expectSame(small, readTin(p));
  EXPECT_EQ(dir.files(), std::vector<std::string>{"t.afmtin"});
}

TEST(TinFile, TheBuiltTinValidatesAndBrokenOnesDoNot) {
  const Tin tin = fullTin();
  EXPECT_NO_THROW(tin.validate("the TIN"));
  {
    Tin bad = tin;
    bad.triangles[5][1] = static_cast<std::int32_t>(bad.vertices.size());
    EXPECT_THROW(bad.validate("the TIN"), GeometryError);
  }
  {
    Tin bad = tin;
    bad.triangles[5][0] = -3;
    EXPECT_THROW(bad.validate("the TIN"), GeometryError);
  }
  {
    Tin bad = tin;
    bad.mask.pop_back();
    EXPECT_THROW(bad.validate("the TIN"), GeometryError);
  }
  {
    Tin bad = tin;
    bad.neighbors.push_back({kNoNeighbor, kNoNeighbor, kNoNeighbor});
    EXPECT_THROW(bad.validate("the TIN"), GeometryError);
  }
  {
    Tin bad = tin;
    bad.neighbors[2][0] = static_cast<std::int32_t>(bad.triangles.size()) + 4;
    EXPECT_THROW(bad.validate("the TIN"), GeometryError);
  }
  {
    // A one-sided adjacency: triangle t names u, but u does not name t.
    Tin bad = tin;
    std::size_t t = 0;
    std::size_t i = 0;
    while (bad.neighbors[t][i] == kNoNeighbor) {
      if (++i == 3) {
        i = 0;
        ++t;
      }
    }
    const auto u = static_cast<std::size_t>(bad.neighbors[t][i]);
    for (auto& n : bad.neighbors[u]) {
      if (n == static_cast<std::int32_t>(t)) n = kNoNeighbor;
    }
    try {
      bad.validate("the broken TIN");
      FAIL();
    } catch (const GeometryError& e) {
      EXPECT_NE(std::string(e.what()).find("the broken TIN"), std::string::npos) << e.what();
    }
  }
}

TEST(TinFile, AnInconsistentTinIsNotWritten) {
  ScratchDir dir;
  Tin bad = fullTin();
  bad.mask.pop_back();
  EXPECT_THROW(writeTin(dir / "bad.afmtin", bad), GeometryError);
  EXPECT_TRUE(dir.files().empty());
  EXPECT_THROW(writeTin(dir / "missing" / "t.afmtin", fullTin()), IoError);
}

TEST(TinFile, AMissingFileIsAnIoErrorNamingIt) {
  ScratchDir dir;
  expectReadFails<IoError>(dir / "none.afmtin", "no such file");
}

TEST(TinFile, AHeaderClaimingTwoToThe32PointsOrTrianglesIsRefusedBeforeAnyAllocation) {
  ScratchDir dir;
  const fs::path good = dir / "good.afmtin";
  writeTin(good, fullTin());
  const std::string bytes = bytesOf(good);
  for (const std::size_t offset : {std::size_t{32}, std::size_t{40}}) {  // vertexCount, triangleCount
    SCOPED_TRACE("header field at byte " + std::to_string(offset));
    std::string claimed = bytes;
    const std::uint64_t huge = 1ULL << 32;
    std::memcpy(claimed.data() + offset, &huge, sizeof huge);
    const fs::path p = dir / ("huge" + std::to_string(offset) + ".afmtin");
    writeBytes(p, claimed);
    expectReadFails<ParseError>(p, "its header gives impossible sizes");
    // As long as the header claims (a sparse file of 200 GB on disk): still refused, not allocated.
    fs::resize_file(p, 200ULL << 30);
    expectReadFails<ParseError>(p, "a TIN has at most 2147483647 of each");
    fs::remove(p);
  }
}

TEST(TinFile, ATruncatedFileIsAParseErrorNamingIt) {
  ScratchDir dir;
  const fs::path good = dir / "good.afmtin";
  writeTin(good, fullTin());
  const std::string bytes = bytesOf(good);
  for (std::size_t keep : {bytes.size() - 1, bytes.size() - 4, bytes.size() / 2, std::size_t{64}, std::size_t{63},
                           std::size_t{20}, std::size_t{8}}) {
    SCOPED_TRACE("kept " + std::to_string(keep) + " bytes");
    const fs::path p = dir / ("cut" + std::to_string(keep) + ".afmtin");
    writeBytes(p, bytes.substr(0, keep));
    expectReadFails<ParseError>(p, "truncated");
  }
  // Extra bytes after the checksum are corrupt too.
  const fs::path longer = dir / "longer.afmtin";
  writeBytes(longer, bytes + "xx");
  expectReadFails<ParseError>(longer, "past its end");
}

TEST(TinFile, AFlippedByteFailsTheChecksum) {
  ScratchDir dir;
  const Tin tin = fullTin();
  const fs::path good = dir / "good.afmtin";
  writeTin(good, tin);
  const std::string bytes = bytesOf(good);
  const std::size_t wkt = tin.frame.crs.wkt().size();
  const std::size_t meta = tin.metadata.size();
  const std::size_t vertices = 64 + wkt + meta;
  const std::size_t triangles = vertices + 24 * tin.vertices.size();
  const std::size_t mask = triangles + 24 * tin.triangles.size();
  // In the origin, the WKT, the metadata, a vertex depth, a triangle, a neighbour, the mask and the CRC itself.
  for (std::size_t at : {std::size_t{20}, std::size_t{64 + 10}, 64 + wkt + 3, vertices + 24 * 5 + 17, triangles + 40,
                         triangles + 12 * tin.triangles.size() + 8, mask + 2, bytes.size() - 1}) {
    SCOPED_TRACE("byte " + std::to_string(at));
    const fs::path p = dir / ("flipped" + std::to_string(at) + ".afmtin");
    writeBytes(p, bytes);
    patchByte(p, at, static_cast<char>(bytes[at] ^ 0x10));
    expectReadFails<ParseError>(p, "checksum");
  }
}

TEST(TinFile, NoSingleFlippedByteAnywhereIsAccepted) {
  ScratchDir dir;
  Tin tin = triangulate({{0, 0, 1}, {0, 1, 2}, {1, 0, 3}, {1, 1, 4.5}, {0.5, 2, 1}}, DuplicateRule::Shoalest);
  tin.metadata = "{\"a\":1}";
  const fs::path good = dir / "good.afmtin";
  writeTin(good, tin);
  const std::string bytes = bytesOf(good);
  const fs::path p = dir / "flipped.afmtin";
  writeBytes(p, bytes);
  for (std::size_t at = 0; at < bytes.size(); ++at) {
    for (unsigned char bit : {std::uint8_t{0x01}, std::uint8_t{0x80}}) {
      SCOPED_TRACE("byte " + std::to_string(at) + ", bit " + std::to_string(bit));
      patchByte(p, at, static_cast<char>(static_cast<unsigned char>(bytes[at]) ^ bit));
      expectReadFails<ParseError>(p);
      patchByte(p, at, bytes[at]);
    }
  }
  EXPECT_NO_THROW((void)readTin(p));  // restored, it reads again
}

// Sets the version field and recomputes the checksum, so the version is the only defect.
std::string withVersion(std::string bytes, std::uint32_t version) {
  std::memcpy(bytes.data() + 8, &version, 4);
  const auto body = bytes.size() - 4;
  const auto c =
      static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(body)));
  std::memcpy(bytes.data() + body, &c, 4);
  return bytes;
}

TEST(TinFile, ANewerFormatVersionIsAParseErrorNamingFileAndVersion) {
  ScratchDir dir;
  const fs::path good = dir / "good.afmtin";
  writeTin(good, fullTin());
  const std::string bytes = bytesOf(good);
  // The recomputed checksum is right: the same version reads back.
  const fs::path same = dir / "v1.afmtin";
  writeBytes(same, withVersion(bytes, kTinFormatVersion));
  EXPECT_NO_THROW((void)readTin(same));
  const fs::path p = dir / "v99.afmtin";
  writeBytes(p, withVersion(bytes, 99));
  expectReadFails<ParseError>(p, "version 99");
  const fs::path zero = dir / "v0.afmtin";
  writeBytes(zero, withVersion(bytes, 0));
  expectReadFails<ParseError>(zero, "version 0");
}

TEST(TinFile, AFileThatIsNotATinIsAParseErrorNamingIt) {
  ScratchDir dir;
  const fs::path text = dir / "points.xyz";
  writeBytes(text,
             "# crs: EPSG:32619\nx,y,depth\n327600.00,4690400.00,3.25\n327604.00,4690400.00,3.50\n"
             "327608.00,4690400.00,3.75\n");
  expectReadFails<ParseError>(text, "not an afm TIN");
  const fs::path tiny = dir / "tiny.afmtin";
  writeBytes(tiny, "AFM");
  expectReadFails<ParseError>(tiny, "not an afm TIN");
  const fs::path empty = dir / "empty.afmtin";
  writeBytes(empty, "");
  expectReadFails<ParseError>(empty, "not an afm TIN");
  const fs::path png = dir / "image.afmtin";
  std::string bytes("\x89PNG\r\n\x1a\n", 8);
  bytes.append(200, '\0');
  writeBytes(png, bytes);
  expectReadFails<ParseError>(png, "not an afm TIN");
}

}  // namespace
}  // namespace afm::terrain

namespace afm::terrain {
namespace {

TEST(TinBounds, AreTheExtentOfEveryVertexAndInfiniteWithoutAny) {
  Tin tin;
  const TinBounds none = tin.bounds();
  EXPECT_TRUE(std::isinf(none.minNorth) && none.minNorth > 0);
  EXPECT_TRUE(std::isinf(none.maxDepth) && none.maxDepth < 0);
  tin.vertices = {{-5, 10, 3}, {20, -4, 12.5}, {7, 30, -1}};
  const TinBounds b = tin.bounds();
  EXPECT_DOUBLE_EQ(b.minNorth, -5);
  EXPECT_DOUBLE_EQ(b.maxNorth, 20);
  EXPECT_DOUBLE_EQ(b.minEast, -4);
  EXPECT_DOUBLE_EQ(b.maxEast, 30);
  EXPECT_DOUBLE_EQ(b.minDepth, -1);
  EXPECT_DOUBLE_EQ(b.maxDepth, 12.5);
}

}  // namespace
}  // namespace afm::terrain
