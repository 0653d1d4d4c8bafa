#include "afm/core/AtomicFile.hpp"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <sstream>

#include "afm/core/Error.hpp"
#include "afm/core/Memory.hpp"

namespace afm {
namespace fs = std::filesystem;

namespace {
std::atomic<unsigned> tempCounter{0};
}

AtomicOutput::AtomicOutput(fs::path target) : target_(std::move(target)) {
  fs::path dir = target_.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw IoError("cannot write '" + target_.string() + "': the directory '" + dir.string() +
                  "' does not exist; create it first");
  }
  std::string name(".");
  name.append(target_.stem().string());
  name.append(".afmtmp-");
  name.append(std::to_string(::getpid()));
  name.push_back('-');
  name.append(std::to_string(tempCounter.fetch_add(1)));
  name.append(target_.extension().string());
  temp_ = dir / name;
  fs::remove_all(temp_, ec);
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(temp_, ec);
  }
}

void AtomicOutput::commit() {
  std::error_code ec;
  if (fs::is_directory(temp_, ec) && fs::exists(target_, ec)) fs::remove_all(target_, ec);
  fs::rename(temp_, target_, ec);
  if (ec) {
    throw IoError("cannot move the finished output onto '" + target_.string() + "': " + ec.message());
  }
  committed_ = true;
}

void writeFileAtomically(const fs::path& target, const std::string& bytes) {
  AtomicOutput out(target);
  {
    std::ofstream f(out.tempPath(), std::ios::binary | std::ios::trunc);
    if (!f) throw IoError("cannot create '" + target.string() + "': permission denied or no space");
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.flush();
    if (!f) throw IoError("cannot write '" + target.string() + "': the disk may be full");
  }
  out.commit();
}

std::string readFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError("cannot open '" + path.string() + "': no such file");
  if (fs::is_directory(path, ec)) throw IoError("cannot read '" + path.string() + "': it is a directory, not a file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError("cannot open '" + path.string() + "': permission denied");
  std::string s;
  f.seekg(0, std::ios::end);
  auto n = f.tellg();
  if (n < 0) throw IoError("cannot read '" + path.string() + "'");
  s.reserve(static_cast<size_t>(n));
  adviseHugePages(s.data(), static_cast<size_t>(n));
  s.resize(static_cast<size_t>(n));
  f.seekg(0);
  f.read(s.data(), n);
  if (!f) throw IoError("cannot read '" + path.string() + "'");
  return s;
}

std::string readTextFile(const fs::path& path, std::size_t maxLineBytes) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError("cannot open '" + path.string() + "': no such file");
  if (fs::is_directory(path, ec)) throw IoError("cannot read '" + path.string() + "': it is a directory, not a file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError("cannot open '" + path.string() + "': permission denied");
  std::string s;
  if (fs::is_regular_file(path, ec)) {
    const auto n = fs::file_size(path, ec);
    if (!ec) s.reserve(static_cast<std::size_t>(n));
  }
  constexpr std::size_t kBlock = std::size_t{1} << 20;
  std::size_t lineStart = 0;  // where the line under way began
  std::size_t line = 1;
  while (f) {
    const std::size_t old = s.size();
    s.resize(old + kBlock);
    f.read(s.data() + old, static_cast<std::streamsize>(kBlock));
    s.resize(old + static_cast<std::size_t>(f.gcount()));
    for (std::size_t nl = s.find('\n', old); nl != std::string::npos; nl = s.find('\n', nl + 1)) {
      if (nl - lineStart > maxLineBytes) break;
      lineStart = nl + 1;
      ++line;
    }
    if (s.size() - lineStart > maxLineBytes) {
      throw ParseError(path.string() + ":" + std::to_string(line) + ": the line is longer than " +
                       std::to_string(maxLineBytes) + " bytes, the longest afm reads; is this a text file?");
    }
  }
  if (f.bad()) throw IoError("cannot read '" + path.string() + "'");
  return s;
}

}  // namespace afm
