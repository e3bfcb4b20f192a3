#pragma once
// One run per output folder. A RunFolder creates the folder if needed, takes an exclusive lock
// on it for its lifetime (a second run into the same folder fails at once, naming the first
// run's pid), and removes an earlier run's outputs (only the files stereoped writes, by name),
// so that a folder always holds exactly one run. Until Keep() (the first frame done), what the run
// wrote is its own scratch: if it ends without, its files are removed again, and the folder too
// if it created it, so that a run that produced nothing leaves nothing.

#include <cstdio>
#include <string>
#include <vector>

namespace stereoped::app {

class RunFolder {
 public:
  enum class Mode {
    kNewRun,  // an earlier run's outputs are removed
    kResume,  // they are kept, and kept whatever happens (run --resume continues them)
  };
  // Throws std::runtime_error naming the folder: it cannot be created or written, or another
  // run holds it (with that run's pid).
  explicit RunFolder(const std::string& dir, Mode mode = Mode::kNewRun);
  ~RunFolder();
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;

  const std::string& dir() const { return dir_; }
  std::string Path(const std::string& name) const;
  // The run has produced something: its files stay whatever happens next.
  void Keep() { keep_ = true; }
  bool kept() const { return keep_; }
  // How many files of an earlier run were removed.
  int removed() const { return removed_; }

  // The names stereoped writes into a run folder (fixed names and per-frame PNG patterns).
  static bool IsRunOutput(const std::string& file_name);

 private:
  std::string dir_;
  int lock_fd_ = -1;
  bool created_ = false;
  bool keep_ = false;
  int removed_ = 0;
};

// A text file written a whole line at a time: each line is one write, so that a reader (or a
// crash) only ever sees complete lines; a write that fails part-way (a full disk, a file-size
// limit) is cut off again. Throws std::runtime_error naming the path.
class LineFile {
 public:
  enum class Mode {
    kNew,     // created, or emptied
    kAppend,  // an existing file continued at its end (run --resume)
  };
  LineFile() = default;
  explicit LineFile(const std::string& path, Mode mode = Mode::kNew);
  ~LineFile();
  LineFile(LineFile&& other) noexcept;
  LineFile& operator=(LineFile&& other) noexcept;
  bool is_open() const { return file_ != nullptr; }
  void WriteLine(const std::string& line);  // `line` without the newline
  // Replaces the last character before the final newline (the .idl's closing '.'), then closes.
  void CloseReplacingLastChar(char c);
  void Close();

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

}  // namespace stereoped::app
