#include "src/io/gnuplot.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string_view>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

extern char** environ;

namespace pendular::io {
namespace {

/// Spawns gnuplot in `folder`: 0 on success, else the errno of the failed spawn.
int spawn_gnuplot(const std::filesystem::path& folder, const std::string& script_name, pid_t& pid) {
  posix_spawn_file_actions_t actions;
  if (const int failed = posix_spawn_file_actions_init(&actions)) return failed;
  int status = posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  if (!status) status = posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  if (!status) status = posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  if (!status) status = posix_spawn_file_actions_addchdir_np(&actions, folder.c_str());  // glibc >= 2.29
  if (!status) {
    std::string program = "gnuplot";
    std::string script = script_name;
    std::vector<char*> argv = {program.data(), script.data(), nullptr};
    status = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv.data(), environ);
  }
  posix_spawn_file_actions_destroy(&actions);
  return status;
}

}  // namespace

bool gnuplot_installed() {
  const char* path = std::getenv("PATH");
  std::string_view dirs = path ? path : "/usr/bin:/bin";
  while (true) {
    const std::size_t colon = dirs.find(':');
    const std::string dir(dirs.substr(0, colon));
    const std::filesystem::path candidate = std::filesystem::path(dir.empty() ? "." : dir) / "gnuplot";
    if (::access(candidate.c_str(), X_OK) == 0) return true;
    if (colon == std::string_view::npos) return false;
    dirs.remove_prefix(colon + 1);
  }
}

bool run_gnuplot(const std::filesystem::path& folder, const std::string& script_name) {
  const std::string script = (folder / script_name).string();
  pid_t pid = 0;
  const int spawned = spawn_gnuplot(folder, script_name, pid);
  if (spawned == ENOENT && gnuplot_installed()) {  // gnuplot is there: the folder is not
    fmt::print(stderr, "warning: gnuplot failed on {}: {}\n", script, std::strerror(spawned));
    return false;
  }
  if (spawned == ENOENT) {
    fmt::print(stderr, "warning: gnuplot not found; plot script left at {}\n", script);
    return false;
  }
  if (spawned != 0) {
    fmt::print(stderr, "warning: gnuplot failed on {}: {}\n", script, std::strerror(spawned));
    return false;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      fmt::print(stderr, "warning: gnuplot failed on {}: {}\n", script, std::strerror(errno));
      return false;
    }
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    fmt::print(stderr, "warning: gnuplot failed on {}\n", script);
    return false;
  }
  return true;
}

std::string gnuplot_quoted(std::string_view text) {
  std::string quoted = "'";
  for (const char ch : text) {
    if (ch == '\'')
      quoted += "''";
    else if (ch == '\n' || ch == '\r')
      quoted += ' ';  // a line break would end the script's line; a title shows it as a space
    else
      quoted += ch;
  }
  return quoted + "'";
}

}  // namespace pendular::io
