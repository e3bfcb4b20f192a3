#include "app/run_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <regex>
#include <stdexcept>
#include <system_error>

namespace stereoped::app {
namespace fs = std::filesystem;
namespace {

constexpr const char* kLockName = ".stereoped-run.lock";

}  // namespace

bool RunFolder::IsRunOutput(const std::string& name) {
  static const std::regex kOutputs(
      R"((detections\.idl|detections\.jsonl|timing\.csv|timing\.json|config\.yaml|misses\.csv|run\.json|tracks\.csv|tracks_birdseye\.png|(disparity|labels|detections)_\d{8}\.png)(\.part)?)");
  return std::regex_match(name, kOutputs);
}

RunFolder::RunFolder(const std::string& dir, Mode mode) : dir_(dir), keep_(mode == Mode::kResume) {
  std::error_code ec;
  created_ = !fs::exists(dir, ec);
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir, ec)) {
    throw std::runtime_error(dir + ": output folder cannot be created (" +
                             (ec ? ec.message() : std::string("not a folder")) + ")");
  }
  const std::string lock = Path(kLockName);
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) {
    const std::string why = std::strerror(errno);
    if (created_) fs::remove(dir, ec);
    throw std::runtime_error(dir + ": output folder is not writable (" + why + ")");
  }
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {0};
    const ssize_t n = ::pread(lock_fd_, pid, sizeof(pid) - 1, 0);
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw std::runtime_error(dir + ": another stereoped run (pid " +
                             (n > 0 ? std::string(pid, static_cast<size_t>(n)) : std::string("?")) +
                             ") is writing into this folder; wait for it or choose another --out");
  }
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(lock_fd_, 0) != 0 || ::pwrite(lock_fd_, pid.data(), pid.size(), 0) < 0) {
    // The lock holds without the pid; the message of a second run just lacks it.
  }
  // An earlier run's outputs go: a folder holds one run (unless this run continues it).
  if (mode == Mode::kResume) return;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (e.is_regular_file(ec) && IsRunOutput(e.path().filename().string())) {
      if (fs::remove(e.path(), ec)) ++removed_;
    }
  }
}

RunFolder::~RunFolder() {
  std::error_code ec;
  if (!keep_) {
    for (const fs::directory_entry& e : fs::directory_iterator(dir_, ec)) {
      if (e.is_regular_file(ec) && IsRunOutput(e.path().filename().string()))
        fs::remove(e.path(), ec);
    }
  }
  if (lock_fd_ >= 0) {
    ::close(lock_fd_);
    fs::remove(Path(kLockName), ec);
  }
  if (created_ && !keep_ && fs::is_empty(dir_, ec)) fs::remove(dir_, ec);
}

std::string RunFolder::Path(const std::string& name) const {
  return (fs::path(dir_) / name).string();
}

LineFile::LineFile(const std::string& path, Mode mode) : path_(path) {
  // Appending opens for update at the end, not with "a": CloseReplacingLastChar writes before it.
  file_ = std::fopen(path.c_str(), mode == Mode::kAppend ? "r+b" : "wb");
  if (!file_) throw std::runtime_error(path + ": cannot be written (" + std::strerror(errno) + ")");
  // Unbuffered: each line is one write(2) (WriteLine flushed every line anyway), so a failed
  // write leaves nothing in a buffer that closing would later add after the cut.
  std::setvbuf(file_, nullptr, _IONBF, 0);
  if (mode == Mode::kAppend && std::fseek(file_, 0, SEEK_END) != 0) {
    const std::string why = std::strerror(errno);
    Close();
    throw std::runtime_error(path + ": cannot be continued (" + why + ")");
  }
}

LineFile::~LineFile() { Close(); }

LineFile::LineFile(LineFile&& other) noexcept : path_(std::move(other.path_)), file_(other.file_) {
  other.file_ = nullptr;
}

LineFile& LineFile::operator=(LineFile&& other) noexcept {
  if (this != &other) {
    Close();
    path_ = std::move(other.path_);
    file_ = other.file_;
    other.file_ = nullptr;
  }
  return *this;
}

void LineFile::WriteLine(const std::string& line) {
  if (!file_) throw std::runtime_error(path_ + ": written after it was closed");
  std::string whole = line;
  whole += '\n';
  const long before = std::ftell(file_);
  if (std::fwrite(whole.data(), 1, whole.size(), file_) != whole.size() ||
      std::fflush(file_) != 0) {
    const std::string why = std::strerror(errno);
    // A full disk or a file-size limit takes part of the line: it is cut off again, so that the
    // file still ends with its last whole line (what eval and --resume read).
    const bool cut = before >= 0 && ::ftruncate(::fileno(file_), before) == 0 &&
                     std::fseek(file_, before, SEEK_SET) == 0;
    throw std::runtime_error(path_ + ": write failed (" + why + "; disk full?)" +
                             (cut ? "" : "; its last line may be partial"));
  }
}

void LineFile::CloseReplacingLastChar(char c) {
  if (!file_) return;
  const long end = std::ftell(file_);
  if (end >= 2 && std::fseek(file_, end - 2, SEEK_SET) == 0) {
    std::fputc(c, file_);
    std::fflush(file_);
  }
  Close();
}

void LineFile::Close() {
  if (file_) std::fclose(file_);
  file_ = nullptr;
}

}  // namespace stereoped::app
