#include "simulation/plots.hpp"

#include <signal.h>
#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "core/stop.hpp"

extern char** environ;

namespace pebsim::simulation {

namespace fs = std::filesystem;

std::string find_source_dir(const std::string& hint, const std::string& executable_path) {
  auto ok = [](const fs::path& p) { return fs::exists(p / "tools" / "plot_results.py"); };
  if (!hint.empty() && ok(hint)) return hint;
  std::error_code ec;
  fs::path exe = fs::weakly_canonical(executable_path, ec);
  for (fs::path p = exe.parent_path(); !p.empty() && p != p.parent_path(); p = p.parent_path())
    if (ok(p)) return p.string();
#ifdef PEBSIM_SOURCE_DIR
  if (ok(PEBSIM_SOURCE_DIR)) return PEBSIM_SOURCE_DIR;
#endif
  const fs::path tree = fs::path(__FILE__).parent_path().parent_path().parent_path();
  if (ok(tree)) return tree.string();  // the source tree this file was built from
  return "";
}

void draw_figures(const std::string& source_dir, io::OutputFolder& folder,
                  const std::string& script_name) {
  const fs::path script = fs::path(source_dir) / "tools" / script_name;
  if (source_dir.empty() || !fs::exists(script)) {
    spdlog::warn("tools/{} not found: no figures drawn (the data files are complete)", script_name);
    return;
  }
  folder.subfolder("figures");
  const auto before = folder.list("figures");
  const std::string cmd =
      "/usr/bin/python3 '" + script.string() + "' '" + folder.path().string() + "'";
  if (stop_requested()) {
    spdlog::info("stopped: no figures drawn (the data files are complete); draw them with: {}",
                 cmd);
    return;
  }
  // Not std::system: it ignores SIGINT in the caller while the child runs. The script runs as a
  // child that is polled, and killed on a stop request (SIGINT/SIGTERM, docs/reliability.md).
  std::string python = "/usr/bin/python3", path = script.string(), dir = folder.path().string();
  char* argv[] = {python.data(), path.data(), dir.data(), nullptr};
  pid_t pid = 0;
  if (posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv, environ) != 0) {
    spdlog::warn("cannot start {}: no figures drawn (the data files are complete)", python);
    return;
  }
  int status = 0, rc = -1;
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) {
      rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      break;
    }
    if (w < 0 && errno != EINTR) break;
    if (stop_requested()) {
      kill(pid, SIGTERM);
      waitpid(pid, &status, 0);
      folder.adopt_new_files("figures", before);
      spdlog::info("stopped: figures not finished (the data files are complete); redraw: {}", cmd);
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  folder.adopt_new_files("figures", before);
  if (rc != 0)
    spdlog::warn(
        "figure script failed (exit {}): is python3-matplotlib installed? Data files are "
        "complete; rerun: {}",
        rc, cmd);
}

}  // namespace pebsim::simulation
