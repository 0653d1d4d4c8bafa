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

}  // namespace afm
