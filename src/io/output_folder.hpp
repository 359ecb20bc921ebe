#pragma once
/// The output folder of a run: one policy for every run kind (docs/reliability.md).
///
/// - A folder is taken only when it does not exist, is empty, or holds a pebsim result: its
///   manifest `.pebsim-files`, or (written by pebsim before the manifest existed) a summary.json
///   with pebsim's keys. Anything else is refused, naming the folder.
/// - The manifest is locked (flock) for the whole run: a second run into the same folder is
///   refused while the first is alive; the lock dies with the process, even on SIGKILL.
/// - Every file a run writes is registered in the manifest *before* it is created, so a killed
///   run's folder is still recognised as pebsim's.
/// - clear_previous() removes the files the earlier result's manifest lists, and nothing else:
///   the user's files beside and inside the folder are never touched. Old and new results are
///   never mixed.
/// - summary.json is written last (atomically); a folder without it, or whose `status` is not
///   "completed", holds no complete result.
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace pebsim::io {

class OutputFolder {
 public:
  /// Name of the manifest inside the folder.
  static constexpr const char* manifest_name = ".pebsim-files";

  /// Checks that `dir` may receive a result, creates it and takes the lock. Throws pebsim::Error
  /// (naming the folder) for a file, a foreign folder, a folder another run is writing, or one
  /// that cannot be created. Writes nothing else yet.
  explicit OutputFolder(const std::string& dir);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  /// The folder, normalised (no trailing slash).
  const std::filesystem::path& path() const { return path_; }

  /// Removes the earlier result's files (those its manifest lists, and their `NAME.tmp`
  /// siblings), except the names in `keep` (e.g. the checkpoint a restart resumes from), and
  /// folders it listed that are then empty. Nothing not listed is touched.
  void clear_previous(const std::set<std::string>& keep = {});

  /// Registers `name` (relative to the folder, e.g. "summary.json", "figures/") as written by
  /// this run, and returns its full path. A file's `NAME.tmp` (atomic writes) is covered too.
  std::string file(const std::string& name);
  /// Registers and creates the subfolder `name`; returns its full path.
  std::string subfolder(const std::string& name);

  /// The regular files now in subfolder `name` (to adopt what a child process writes there).
  std::set<std::string> list(const std::string& name) const;
  /// Registers the regular files of subfolder `name` that are not in `before` (figures drawn by
  /// the Python script).
  void adopt_new_files(const std::string& name, const std::set<std::string>& before);

 private:
  void append(const std::string& entry);
  void remove_entry(const std::string& entry, std::vector<std::filesystem::path>& folders) const;

  std::filesystem::path path_;
  std::FILE* manifest_ = nullptr;
  std::set<std::string> registered_;
  std::vector<std::string> previous_;  ///< the earlier result's entries
};

/// True when `dir` holds a pebsim result (its manifest, or an older pebsim's summary.json).
bool is_pebsim_result(const std::filesystem::path& dir);

}  // namespace pebsim::io
