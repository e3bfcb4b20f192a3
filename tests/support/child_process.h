#pragma once
// A program run as its own process (the real `stereoped` binary, as users start it), its stdout
// and stderr in files.

#include <sys/types.h>

#include <string>
#include <vector>

namespace stereoped::testing {

struct ProcessOutcome {
  int code = -1;  // the exit code, or -1 when the process died of a signal
  std::string out;
  std::string err;
  std::string log() const { return "stdout:\n" + out + "\nstderr:\n" + err; }
};

class ChildProcess {
 public:
  // Starts argv[0] (a path) with the arguments that follow; a start that fails is a test failure.
  explicit ChildProcess(const std::vector<std::string>& argv);
  ~ChildProcess();  // kills and reaps a child that was not waited for
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  void Signal(int sig) const;
  // Waits for the exit: the exit code, or -1 after a signal.
  int Wait();
  std::string out() const;
  std::string err() const;
  std::string log() const { return "stdout:\n" + out() + "\nstderr:\n" + err(); }

 private:
  std::string logs_;
  pid_t pid_ = -1;
  bool waited_ = false;
  int code_ = -1;
};

// Runs argv to its end.
ProcessOutcome RunProcess(const std::vector<std::string>& argv);

}  // namespace stereoped::testing
