#pragma once
//! The .afmtin file (docs/formats.md): little-endian binary with magic, version, CRS WKT,
//! origin, vertices, triangles, neighbours, mask, metadata and a CRC-32 checksum.

#include <filesystem>

#include "afm/terrain/Tin.hpp"

namespace afm::terrain {

constexpr std::uint32_t kTinFormatVersion = 1;

//! Writes atomically. Throws IoError.
void writeTin(const std::filesystem::path& path, const Tin& tin);

//! Reads and checks a file. Throws IoError (missing), ParseError (not a TIN, truncated,
//! corrupt, or written by a newer afm).
Tin readTin(const std::filesystem::path& path);

}  // namespace afm::terrain
