#include "afm/terrain/TinFile.hpp"

#include <zlib.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>

#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Memory.hpp"

static_assert(std::endian::native == std::endian::little, "the .afmtin reader assumes a little-endian machine");

namespace afm::terrain {
namespace {

constexpr char kMagic[8] = {'A', 'F', 'M', 'T', 'I', 'N', '\r', '\n'};

struct Header {
  char magic[8];
  std::uint32_t version;
  std::uint32_t flags;
  double originX;
  double originY;
  std::uint64_t vertexCount;
  std::uint64_t triangleCount;
  std::uint64_t wktBytes;
  std::uint64_t metadataBytes;
};
static_assert(sizeof(Header) == 64);

std::uint32_t crc(const char* data, std::size_t n, std::uint32_t c = 0) {
  while (n > 0) {
    auto chunk = static_cast<uInt>(std::min<std::size_t>(n, 1U << 30));
    c = static_cast<std::uint32_t>(crc32(c, reinterpret_cast<const Bytef*>(data), chunk));
    data += chunk;
    n -= chunk;
  }
  return c;
}

}  // namespace

void writeTin(const std::filesystem::path& path, const Tin& tin) {
  tin.validate("the TIN to write");
  Header h{};
  std::memcpy(h.magic, kMagic, 8);
  h.version = kTinFormatVersion;
  h.originX = tin.frame.originX;
  h.originY = tin.frame.originY;
  h.vertexCount = tin.vertices.size();
  h.triangleCount = tin.triangles.size();
  const std::string& wkt = tin.frame.crs.wkt();
  h.wktBytes = wkt.size();
  h.metadataBytes = tin.metadata.size();

  AtomicOutput out(path);
  {
    std::ofstream f(out.tempPath(), std::ios::binary | std::ios::trunc);
    if (!f) throw IoError("cannot create '" + path.string() + "'");
    std::uint32_t c = 0;
    auto put = [&](const void* p, std::size_t n) {
      f.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
      c = crc(static_cast<const char*>(p), n, c);
    };
    put(&h, sizeof h);
    put(wkt.data(), wkt.size());
    put(tin.metadata.data(), tin.metadata.size());
    put(tin.vertices.data(), tin.vertices.size() * sizeof(Vertex));
    put(tin.triangles.data(), tin.triangles.size() * sizeof(tin.triangles[0]));
    put(tin.neighbors.data(), tin.neighbors.size() * sizeof(tin.neighbors[0]));
    put(tin.mask.data(), tin.mask.size());
    f.write(reinterpret_cast<const char*>(&c), sizeof c);
    f.flush();
    if (!f) throw IoError("cannot write '" + path.string() + "': the disk may be full");
  }
  out.commit();
}

Tin readTin(const std::filesystem::path& path) {
  // Built by appending: GCC 12 at -O3 warns falsely (-Wrestrict) about "'" + std::string.
  std::string name(1, '\'');
  name += path.string();
  name += '\'';
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError("cannot open " + name + ": no such file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError("cannot open " + name + ": permission denied");
  f.seekg(0, std::ios::end);
  const auto size = static_cast<std::uint64_t>(f.tellg());
  f.seekg(0);
  Header h{};
  if (size < sizeof h) {
    if (size >= 8) {
      f.read(h.magic, 8);
      if (std::memcmp(h.magic, kMagic, 8) == 0) {
        throw ParseError(name + " is truncated: " + std::to_string(size) + " bytes, shorter than the TIN header");
      }
    }
    throw ParseError(name + " is not an afm TIN file (.afmtin); create one with 'afm import'");
  }
  f.read(reinterpret_cast<char*>(&h), sizeof h);
  if (std::memcmp(h.magic, kMagic, 8) != 0) {
    throw ParseError(name + " is not an afm TIN file (.afmtin); create one with 'afm import'");
  }
  if (h.version > kTinFormatVersion || h.version == 0) {
    throw ParseError(name + " has TIN format version " + std::to_string(h.version) + "; this afm reads version " +
                     std::to_string(kTinFormatVersion) + " and older, so upgrade afm");
  }
  // Triangles name their vertices by 32-bit signed indices, so a TIN has at most 2^31 - 1
  // vertices and triangles; a header claiming more (2^32 points, say) is refused before
  // anything is allocated, even when the file is as long (sparse) as the header claims.
  const std::uint64_t limit = static_cast<std::uint64_t>(std::numeric_limits<std::int32_t>::max());
  if (h.vertexCount > limit || h.triangleCount > limit || h.wktBytes > (1ULL << 24) || h.metadataBytes > (1ULL << 30)) {
    throw ParseError(name + " is corrupt: its header gives impossible sizes (" + std::to_string(h.vertexCount) +
                     " vertices, " + std::to_string(h.triangleCount) + " triangles; a TIN has at most " +
                     std::to_string(limit) + " of each)");
  }
  const std::uint64_t expected =
      sizeof h + h.wktBytes + h.metadataBytes + h.vertexCount * sizeof(Vertex) + h.triangleCount * (12 + 12 + 1) + 4;
  if (size < expected) {
    throw ParseError(name + " is truncated: " + std::to_string(size) + " bytes of the " + std::to_string(expected) +
                     " its header announces");
  }
  if (size > expected)
    throw ParseError(name + " is corrupt: " + std::to_string(size - expected) + " bytes past its end");

  Tin tin;
  std::string wkt(h.wktBytes, '\0');
  tin.metadata.assign(h.metadataBytes, '\0');
  resizeHuge(tin.vertices, h.vertexCount);
  resizeHuge(tin.triangles, h.triangleCount);
  resizeHuge(tin.neighbors, h.triangleCount);
  resizeHuge(tin.mask, h.triangleCount);
  std::uint32_t c = crc(reinterpret_cast<const char*>(&h), sizeof h);
  auto get = [&](void* p, std::size_t n) {
    f.read(static_cast<char*>(p), static_cast<std::streamsize>(n));
    c = crc(static_cast<const char*>(p), n, c);
  };
  get(wkt.data(), wkt.size());
  get(tin.metadata.data(), tin.metadata.size());
  get(tin.vertices.data(), tin.vertices.size() * sizeof(Vertex));
  get(tin.triangles.data(), tin.triangles.size() * sizeof(tin.triangles[0]));
  get(tin.neighbors.data(), tin.neighbors.size() * sizeof(tin.neighbors[0]));
  get(tin.mask.data(), tin.mask.size());
  std::uint32_t stored = 0;
  f.read(reinterpret_cast<char*>(&stored), sizeof stored);
  if (!f) throw IoError("cannot read " + name);
  if (stored != c)
    throw ParseError(name + " is corrupt: its checksum does not match its contents; re-run 'afm import'");
  tin.frame.originX = h.originX;
  tin.frame.originY = h.originY;
  if (!wkt.empty()) tin.frame.crs = geo::Crs::fromWkt(wkt, name);
  tin.validate(name);
  return tin;
}

}  // namespace afm::terrain
