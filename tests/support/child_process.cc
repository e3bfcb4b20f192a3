#include "tests/support/child_process.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>

#include "tests/support/test_data.h"
#include "tests/support/test_files.h"

extern char** environ;  // NOLINT(readability-redundant-declaration): POSIX, for posix_spawn

namespace stereoped::testing {

ChildProcess::ChildProcess(const std::vector<std::string>& argv) : logs_(MakeTempDir("child")) {
  std::vector<std::string> all = argv;
  std::vector<char*> c_argv;
  for (std::string& a : all) c_argv.push_back(a.data());
  c_argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, (logs_ + "/out").c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, (logs_ + "/err").c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int error = posix_spawn(&pid_, c_argv[0], &actions, nullptr, c_argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) {
    pid_ = -1;
    ADD_FAILURE() << "cannot start " << argv.front() << ": " << std::strerror(error);
  }
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !waited_) {
    kill(pid_, SIGKILL);
    Wait();
  }
}

void ChildProcess::Signal(int sig) const {
  if (pid_ > 0 && !waited_) kill(pid_, sig);
}

int ChildProcess::Wait() {
  if (pid_ <= 0 || waited_) return code_;
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  waited_ = true;
  code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return code_;
}

std::string ChildProcess::out() const { return ReadText(logs_ + "/out"); }
std::string ChildProcess::err() const { return ReadText(logs_ + "/err"); }

ProcessOutcome RunProcess(const std::vector<std::string>& argv) {
  ChildProcess child(argv);
  ProcessOutcome o;
  o.code = child.Wait();
  o.out = child.out();
  o.err = child.err();
  return o;
}

}  // namespace stereoped::testing
