#include "afm/core/AtomicFile.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>

#include "afm/core/Error.hpp"
#include "afm/core/Memory.hpp"

namespace afm {
namespace fs = std::filesystem;

namespace {
std::atomic<unsigned> tempCounter{0};

// The temporaries under way, for SIGINT and SIGTERM: the handler removes them and then dies
// of the signal as it would have, so that an interrupted command leaves no partial file.
// Fixed slots, claimed with an atomic, because a signal handler may not allocate or lock.
constexpr std::size_t kSlots = 256;
constexpr std::size_t kPathBytes = 4096;
struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being filled, 2 live
  char path[kPathBytes];
};
std::array<Slot, kSlots> slots;

// Removes `path` and, when it is a directory, what it holds (a run directory has one level
// of folders), with system calls only (getdents64, unlinkat), which are async-signal-safe.
void removeTreeAt(int parent, const char* name, int depth) {
  if (::unlinkat(parent, name, 0) == 0 || depth > 4) return;
  const int fd = ::openat(parent, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return;
  alignas(8) char buf[2048];
  for (;;) {
    const long n = ::syscall(SYS_getdents64, fd, buf, sizeof buf);
    if (n <= 0) break;
    for (long off = 0; off < n;) {
      struct Entry {
        std::uint64_t ino;
        std::int64_t off;
        unsigned short reclen;
        unsigned char type;
        char name[1];
      };
      const auto* e = reinterpret_cast<const Entry*>(buf + off);
      if (std::strcmp(e->name, ".") != 0 && std::strcmp(e->name, "..") != 0) removeTreeAt(fd, e->name, depth + 1);
      off += e->reclen;
    }
  }
  ::close(fd);
  ::unlinkat(parent, name, AT_REMOVEDIR);
}

extern "C" void removeTemporariesAndDie(int sig) {
  for (auto& s : slots) {
    if (s.state.load() == 2) removeTreeAt(AT_FDCWD, s.path, 0);
  }
  std::signal(sig, SIG_DFL);
  ::raise(sig);
}

void installHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction old {};
      // A signal the caller ignores (nohup) or handles itself stays as it is.
      if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_DFL) {
        struct sigaction sa {};
        sa.sa_handler = removeTemporariesAndDie;
        sigemptyset(&sa.sa_mask);
        ::sigaction(sig, &sa, nullptr);
      }
    }
  });
}

int claimSlot(const std::string& path) {
  if (path.size() >= kPathBytes) return -1;
  installHandlers();
  for (std::size_t i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (slots[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(slots[i].path, path.c_str(), path.size() + 1);
      slots[i].state.store(2);
      return static_cast<int>(i);
    }
  }
  return -1;  // more than kSlots at once: not removed on a signal, but still on every error
}

void releaseSlot(int slot) {
  if (slot >= 0) slots[static_cast<std::size_t>(slot)].state.store(0);
}

}  // namespace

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
  slot_ = claimSlot(temp_.string());
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(temp_, ec);
  }
  releaseSlot(slot_);
}

void AtomicOutput::commit() {
  std::error_code ec;
  if (fs::is_directory(temp_, ec) && fs::exists(target_, ec)) fs::remove_all(target_, ec);
  fs::rename(temp_, target_, ec);
  if (ec) {
    throw IoError("cannot move the finished output onto '" + target_.string() + "': " + ec.message());
  }
  committed_ = true;
  releaseSlot(slot_);
  slot_ = -1;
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

namespace {

// Opens `path` for reading in binary, or throws the IoError that says why not: no such file,
// a directory, or no permission.
std::ifstream openForRead(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError("cannot open '" + path.string() + "': no such file");
  if (fs::is_directory(path, ec)) throw IoError("cannot read '" + path.string() + "': it is a directory, not a file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError("cannot open '" + path.string() + "': permission denied");
  return f;
}

}  // namespace

std::string readFile(const fs::path& path) {
  std::ifstream f = openForRead(path);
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
  std::ifstream f = openForRead(path);
  std::error_code ec;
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
  // A UTF-8 byte-order mark, as spreadsheets and some editors write, is not part of the
  // text: left in, it would be read into the first column's name or the first statement.
  if (s.size() >= 3 && s.compare(0, 3, "\xEF\xBB\xBF") == 0) s.erase(0, 3);
  return s;
}

}  // namespace afm
