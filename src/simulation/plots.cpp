#include "simulation/plots.hpp"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>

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
  const int rc = std::system(cmd.c_str());
  folder.adopt_new_files("figures", before);
  if (rc != 0)
    spdlog::warn(
        "figure script failed (exit {}): is python3-matplotlib installed? Data files are "
        "complete; rerun: {}",
        rc, cmd);
}

}  // namespace pebsim::simulation
