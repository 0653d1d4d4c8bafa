#pragma once
//! Content hashes for run provenance (summary.json names its inputs by hash).

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace afm {

//! 64-bit FNV-1a of the bytes.
std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t seed = 0xcbf29ce484222325ULL);
//! FNV-1a 64 of a file's contents as 16 hex digits, "fnv1a64:0123…"; throws IoError.
std::string hashFile(const std::filesystem::path& path);
//! The same for bytes in memory.
std::string hashText(std::string_view bytes);

}  // namespace afm
