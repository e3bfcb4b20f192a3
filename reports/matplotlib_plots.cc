#include "reports/matplotlib_plots.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>
#include <stdexcept>

#include "io/data_dirs.h"
#include "io/output_files.h"

extern char** environ;  // NOLINT(readability-redundant-declaration): POSIX, for posix_spawnp

namespace stereoped::reports {
namespace {
namespace fs = std::filesystem;

// The script's exit status for "matplotlib is not installed" (plots/stereoped_plot.py).
constexpr int kNoMatplotlib = 3;

std::string Quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct ChildResult {
  bool started = false;
  bool timed_out = false;
  int exit_code = -1;  // -1: killed by a signal
  std::string output;  // stdout and stderr together
  std::string start_error;
};

// Runs argv[0] (searched on the PATH) with its output captured, for at most timeout_s.
ChildResult RunChild(const std::vector<std::string>& args, double timeout_s) {
  ChildResult r;
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) {
    r.start_error = std::string("pipe: ") + std::strerror(errno);
    return r;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (spawned != 0) {
    close(fds[0]);
    r.start_error = std::strerror(spawned);
    return r;
  }
  r.started = true;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  char buffer[4096];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) {
      r.timed_out = true;
      kill(pid, SIGKILL);
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(left));
    if (ready < 0 && errno == EINTR) continue;
    if (ready < 0) break;      // poll itself failed: stop reading, reap the child below
    if (ready == 0) continue;  // timeout: the deadline check above decides
    const ssize_t n = read(fds[0], buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // end of output: the child is done (or closed it)
    // The end matters most (a traceback): keep the last 64 KiB.
    r.output.append(buffer, static_cast<size_t>(n));
    if (r.output.size() > 65536) r.output.erase(0, r.output.size() - 65536);
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  return r;
}

// Interpreters that could not import matplotlib are not asked again by this process: a pyenv
// shim takes 0.4 s to fail, and a command can draw several times.
std::mutex without_matplotlib_mutex;
std::set<std::string> without_matplotlib;

bool KnownWithoutMatplotlib(const std::string& python) {
  const std::lock_guard<std::mutex> lock(without_matplotlib_mutex);
  return without_matplotlib.count(python) > 0;
}

void NoteWithoutMatplotlib(const std::string& python) {
  const std::lock_guard<std::mutex> lock(without_matplotlib_mutex);
  without_matplotlib.insert(python);
}

std::string Trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  const size_t cut = s.size() > 1500 ? s.size() - 1500 : 0;
  return s.substr(cut);
}

}  // namespace

std::string PlotSpecPath(const std::string& png_path) {
  fs::path p(png_path);
  p.replace_extension(".plot.json");
  return p.string();
}

void WritePlotSpecs(const std::vector<PlotRequest>& plots) {
  for (const PlotRequest& plot : plots) {
    std::error_code ec;
    fs::remove(plot.png_path, ec);  // an earlier run's PNG must not count as drawn
    io::WriteFileAtomically(PlotSpecPath(plot.png_path), plot.spec_json + "\n");
  }
}

PlotsDrawn DrawPlots(const std::vector<PlotRequest>& plots, double timeout_s) {
  PlotsDrawn result;
  if (plots.empty()) return result;
  const std::string script = io::ProjectDataDir() + "/plots/stereoped_plot.py";
  if (!fs::is_regular_file(script)) {
    throw std::runtime_error(script + ": the plot script is missing (a broken install?)");
  }
  // $STEREOPED_PYTHON alone when set; else Debian's own first (python3-matplotlib is the
  // dependency scripts/install_deps.sh installs, and a pyenv shim on the PATH takes 0.4 s to
  // fail), then python3 on the PATH (another system, a venv).
  const char* env_python = std::getenv("STEREOPED_PYTHON");
  const std::vector<std::string> pythons =
      env_python != nullptr && *env_python != 0
          ? std::vector<std::string>{env_python}
          : std::vector<std::string>{"/usr/bin/python3", "python3"};
  WritePlotSpecs(plots);
  std::vector<std::string> specs;
  for (const PlotRequest& plot : plots) specs.push_back(PlotSpecPath(plot.png_path));
  for (size_t i = 0; i < pythons.size(); ++i) {
    const std::string& python = pythons[i];
    // The last interpreter is always asked, so that its diagnosis is the one reported.
    if (i + 1 < pythons.size() && KnownWithoutMatplotlib(python)) {
      result.problem =
          "matplotlib is missing for " + python + " (apt-get install python3-matplotlib)";
      continue;
    }
    std::vector<std::string> args = {python, script};
    args.insert(args.end(), specs.begin(), specs.end());
    result.redraw.clear();
    for (const std::string& a : args) {
      result.redraw += (result.redraw.empty() ? "" : " ") + Quoted(a);
    }
    const ChildResult child = RunChild(args, timeout_s);
    // A later interpreter that cannot even start does not hide an earlier one's diagnosis.
    if (!child.started) {
      if (result.problem.empty()) {
        result.problem = python + " cannot be started (" + child.start_error +
                         "): install python3 and python3-matplotlib, or set STEREOPED_PYTHON";
      }
      continue;
    }
    result.problem.clear();
    if (child.exit_code == kNoMatplotlib) {
      NoteWithoutMatplotlib(python);
      result.problem = "matplotlib is missing for " + python +
                       " (apt-get install python3-matplotlib): " + Trimmed(child.output);
      continue;
    }
    if (child.timed_out) {
      result.problem =
          "the plot script ran longer than " + std::to_string(timeout_s) + " s and was stopped";
    } else if (child.exit_code != 0) {
      result.problem = "the plot script failed (" +
                       (child.exit_code < 0 ? std::string("killed by a signal")
                                            : "exit " + std::to_string(child.exit_code)) +
                       "): " + Trimmed(child.output);
    }
    break;
  }
  for (const PlotRequest& plot : plots) result.drawn += fs::is_regular_file(plot.png_path);
  if (result.problem.empty() && result.drawn != static_cast<int>(plots.size())) {
    result.problem = "the plot script wrote " + std::to_string(result.drawn) + " of " +
                     std::to_string(plots.size()) + " PNGs";
  }
  return result;
}

}  // namespace stereoped::reports
