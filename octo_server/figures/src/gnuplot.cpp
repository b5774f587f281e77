#include "octo_server/figures/gnuplot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

extern char** environ;

namespace omni {
namespace fs = std::filesystem;

namespace {

constexpr const char* kInstallHint = "install Debian's gnuplot-nox (scripts/setup does)";

// Runs argv[0] with stdout and stderr sent to `log` (or /dev/null when empty); returns the exit
// status, or -1 when the program could not be started or did not exit normally.
int spawn_and_wait(const std::vector<std::string>& args, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string out = log.empty() ? std::string("/dev/null") : log.string();
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

fs::path find_gnuplot(const std::string& search_path) {
  std::stringstream dirs(search_path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path candidate = fs::path(dir) / "gnuplot";
    if (::access(candidate.c_str(), X_OK) != 0 || fs::is_directory(candidate)) continue;
    if (spawn_and_wait({candidate.string(), "-e", "set terminal pngcairo"}, {}) != 0)
      throw GnuplotError(candidate.string() + " has no pngcairo terminal; " + kInstallHint);
    return fs::absolute(candidate);
  }
  throw GnuplotError(std::string("gnuplot was not found on PATH; ") + kInstallHint);
}

fs::path find_gnuplot() {
  const char* path = std::getenv("PATH");
  return find_gnuplot(path ? path : "");
}

PlotWorkspace::PlotWorkspace() {
  std::string tmpl = (fs::temp_directory_path() / "omni_figures_XXXXXX").string();
  if (!::mkdtemp(tmpl.data()))
    throw GnuplotError("cannot create a temporary folder " + tmpl + ": " + std::strerror(errno));
  dir_ = tmpl;
}

PlotWorkspace::~PlotWorkspace() {
  std::error_code ignored;
  fs::remove_all(dir_, ignored);
}

fs::path PlotWorkspace::write(const std::string& name, const void* bytes, std::size_t size) const {
  const fs::path p = dir_ / name;
  std::ofstream out(p, std::ios::binary);
  out.write(static_cast<const char*>(bytes), static_cast<std::streamsize>(size));
  if (!out.flush()) throw GnuplotError("cannot write plot data " + p.string());
  return p;
}

fs::path PlotWorkspace::write_floats(const std::string& name, const std::vector<float>& values) const {
  return write(name, values.data(), values.size() * sizeof(float));
}

void run_gnuplot(const fs::path& gnuplot, const PlotWorkspace& workspace, const std::string& script) {
  const fs::path script_path = workspace.dir() / "figure.gp";
  workspace.write("figure.gp", script.data(), script.size());
  const fs::path log = workspace.dir() / "gnuplot.log";
  const int status = spawn_and_wait({gnuplot.string(), script_path.string()}, log);
  if (status == 0) return;
  const std::string what = status < 0 ? "could not be run" : "failed (exit status " + std::to_string(status) + ")";
  throw GnuplotError(gnuplot.string() + " " + what + ": " + read_text(log));
}

std::string gnuplot_quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'')
      out += "''";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  return out + "'";
}

}  // namespace omni
