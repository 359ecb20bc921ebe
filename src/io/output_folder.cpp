#include "io/output_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "core/error.hpp"

namespace pebsim::io {

namespace fs = std::filesystem;

namespace {

/// `dir` without a trailing slash ("out/x/" and "out/x" are the same folder).
fs::path normalised(const std::string& dir) {
  if (dir.empty()) fail("the output folder is empty; give --output a folder name");
  fs::path p = fs::path(dir).lexically_normal();
  while (!p.empty() && p.filename().empty() && p.has_parent_path() && p != p.root_path())
    p = p.parent_path();
  return p;
}

/// An entry is a relative path inside the folder: no root, no "..", no empty name.
bool safe_entry(const std::string& entry) {
  if (entry.empty() || entry.front() == '/') return false;
  const fs::path p(entry);
  for (const auto& part : p)
    if (part == ".." || part == ".") return false;
  return true;
}

/// A summary.json (or checkpoint.json) written by a pebsim without the manifest: a JSON object
/// with pebsim's keys.
bool is_old_pebsim_json(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(file, ec))) return false;
  if (fs::file_size(file, ec) > (std::uintmax_t{1} << 24)) return false;
  std::ifstream in(file);
  const auto j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  return j.is_object() && j.contains("simulated_time_s") &&
         (j.contains("wall_time_s") || j.contains("files"));
}

/// The files of an older pebsim result, by the names pebsim wrote (top level and figures/).
std::vector<std::string> old_result_entries(const fs::path& dir) {
  static const std::regex ours(
      "summary\\.json|pebbles\\.csv|dem_log\\.csv|porosity_radial\\.csv|pebbles\\.pvd|"
      "fields\\.csv|velocity_radial\\.csv|fields\\.pvd|coupling_log\\.csv|"
      "pebbles_[0-9]{6}\\.vtp|fields_[0-9]{6}\\.vtr|checkpoint\\.(dem|coupling|json)");
  static const std::regex figure(
      "bed_side_view|porosity_radial|kinetic_energy|porosity_map|temperatures|pressure_axis|"
      "velocity_radial|convergence|velocity_axial_map|pressure_map|fluid_temperature_map|"
      "solid_temperature_map|solid_minus_fluid_map");
  std::vector<std::string> entries;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && std::regex_match(name, ours)) entries.push_back(name);
  }
  if (fs::is_directory(fs::symlink_status(dir / "figures", ec)))
    for (const auto& e : fs::directory_iterator(dir / "figures", ec)) {
      const fs::path name = e.path().filename();
      if (e.is_regular_file() && name.extension() == ".png" &&
          std::regex_match(name.stem().string(), figure))
        entries.push_back("figures/" + name.string());
    }
  return entries;
}

}  // namespace

bool is_pebsim_result(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(fs::symlink_status(dir / OutputFolder::manifest_name, ec)) ||
         is_old_pebsim_json(dir / "summary.json") || is_old_pebsim_json(dir / "checkpoint.json");
}

OutputFolder::OutputFolder(const std::string& dir) : path_(normalised(dir)) {
  const std::string shown = path_.string();
  std::error_code ec;
  const auto status = fs::status(path_, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    fail("cannot use output folder '{}': {}; choose another --output", shown, ec.message());
  const bool manifest = fs::exists(path_ / manifest_name, ec);
  if (fs::exists(status)) {
    if (!fs::is_directory(status))
      fail("output path '{}' is not a folder; choose another --output", shown);
    if (!fs::is_empty(path_, ec) && !is_pebsim_result(path_))
      fail(
          "output folder '{}' exists and is not a pebsim result (no {} or pebsim summary.json); "
          "choose another --output: pebsim never writes into a folder of other files",
          shown, manifest_name);
  }
  fs::create_directories(path_, ec);
  if (ec) fail("cannot create output folder '{}': {}", shown, ec.message());

  const fs::path m = path_ / manifest_name;
  // Read the earlier result's entries before the manifest is rewritten.
  if (manifest) {
    std::ifstream in(m);
    for (std::string line; std::getline(in, line);)
      if (!line.empty() && line.front() != '#' && safe_entry(line)) previous_.push_back(line);
  } else if (is_pebsim_result(path_)) {
    previous_ = old_result_entries(path_);
  }
  const int fd = ::open(m.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0)
    fail("cannot write '{}': {}; is the output folder writable?", m.string(), std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    fail(
        "another pebsim run is writing into '{}' (its manifest {} is locked); wait for it to "
        "finish or choose another --output",
        shown, manifest_name);
  }
  manifest_ = ::fdopen(fd, "a");
  if (!manifest_) {
    ::close(fd);
    fail("cannot write '{}'", m.string());
  }
}

OutputFolder::~OutputFolder() {
  if (manifest_) std::fclose(manifest_);  // closing the descriptor releases the lock
}

void OutputFolder::remove_entry(const std::string& entry, std::vector<fs::path>& folders) const {
  const fs::path p = path_ / entry;
  std::error_code ec;
  // Never follow a link out of the folder: every parent inside it must be a real folder.
  for (fs::path parent = fs::path(entry).parent_path(); !parent.empty();
       parent = parent.parent_path())
    if (fs::is_symlink(path_ / parent, ec)) return;
  if (entry.back() == '/') {
    if (fs::is_directory(fs::symlink_status(p, ec))) folders.push_back(p);
    return;
  }
  for (const fs::path& f : {p, fs::path(p.string() + ".tmp")})
    if (fs::is_regular_file(fs::symlink_status(f, ec))) fs::remove(f, ec);
}

void OutputFolder::clear_previous(const std::set<std::string>& keep) {
  std::vector<fs::path> folders;
  for (const std::string& e : previous_)
    if (!keep.count(e)) remove_entry(e, folders);
  std::error_code ec;
  // Deepest first; fs::remove leaves a folder that still holds the user's files.
  std::sort(folders.rbegin(), folders.rend());
  for (const fs::path& f : folders)
    if (fs::is_empty(f, ec)) fs::remove(f, ec);
  // Start the manifest anew: this run's entries (and the kept ones) only.
  const fs::path m = path_ / manifest_name;
  if (::ftruncate(::fileno(manifest_), 0) != 0)
    fail("cannot rewrite '{}': {}", m.string(), std::strerror(errno));
  std::fputs(
      "# files written by pebsim into this folder; its next run here removes these and\n"
      "# nothing else (docs/reliability.md)\n",
      manifest_);
  std::fflush(manifest_);
  registered_.clear();
  for (const std::string& e : previous_)
    if (keep.count(e) && fs::exists(path_ / e, ec)) append(e);
  previous_.clear();
}

void OutputFolder::append(const std::string& entry) {
  if (!registered_.insert(entry).second) return;
  std::fputs(entry.c_str(), manifest_);
  std::fputc('\n', manifest_);
  if (std::fflush(manifest_) != 0)
    fail("cannot write '{}': {}", (path_ / manifest_name).string(), std::strerror(errno));
}

std::string OutputFolder::file(const std::string& name) {
  if (!safe_entry(name) || name.back() == '/')
    throw std::logic_error("OutputFolder::file: not a file name inside the folder: " + name);
  append(name);
  return (path_ / name).string();
}

std::string OutputFolder::subfolder(const std::string& name) {
  if (!safe_entry(name))
    throw std::logic_error("OutputFolder::subfolder: not a name inside the folder: " + name);
  const std::string entry = name.back() == '/' ? name : name + "/";
  append(entry);
  const fs::path p = path_ / name;
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec) fail("cannot create '{}': {}", p.string(), ec.message());
  return p.string();
}

std::set<std::string> OutputFolder::list(const std::string& name) const {
  std::set<std::string> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(path_ / name, ec))
    if (e.is_regular_file()) files.insert(e.path().filename().string());
  return files;
}

void OutputFolder::adopt_new_files(const std::string& name, const std::set<std::string>& before) {
  const std::string prefix = name.back() == '/' ? name : name + "/";
  for (const std::string& f : list(name))
    if (!before.count(f)) append(prefix + f);
}

}  // namespace pebsim::io
