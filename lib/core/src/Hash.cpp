#include "afm/core/Hash.hpp"

#include <cstdio>
#include <fstream>
#include <vector>

#include "afm/core/Error.hpp"

namespace afm {

std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t seed) {
  std::uint64_t h = seed;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

namespace {
std::string hex(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return std::string("fnv1a64:") + buf;
}
}  // namespace

std::string hashText(std::string_view bytes) {
  return hex(fnv1a64(bytes));
}

std::string hashFile(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError("cannot open '" + path.string() + "' to hash it");
  std::vector<char> buf(1 << 20);
  std::uint64_t h = 0xcbf29ce484222325ULL;
  while (f) {
    f.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const auto n = static_cast<std::size_t>(f.gcount());
    if (n == 0) break;
    h = fnv1a64(std::string_view(buf.data(), n), h);
  }
  return hex(h);
}

}  // namespace afm
