#pragma once
/// VTK XML files (.vtp, .vtr) with their data arrays as ASCII text or as zlib-compressed binary
/// appended data (VTK's block format, UInt64 headers), written atomically.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/named_choices.hpp"

namespace pebsim::io {

/// How a VTK XML file stores its arrays: `binary` (appended raw, zlib-compressed) or `ascii`.
enum class VtkFormat { binary, ascii };

/// The case-file names of the formats (`[output] vtk_format`), in the order of the enum.
/// The registry of VTK formats (core/named_choices.hpp), and its names.
const NamedChoices<VtkFormat>& vtk_formats();
const std::vector<std::string>& vtk_format_names();
/// The case-file name of a format.
std::string_view vtk_format_name(VtkFormat format);
/// The format of a case-file name; throws pebsim::Error listing the valid names otherwise.
VtkFormat vtk_format_from_name(std::string_view name);

/// Uncompressed bytes per zlib block of a binary array (VTK's default block size).
inline constexpr std::size_t vtk_block_size = 32768;

/// One VTK XML file built in memory: elements are opened and closed in order, data arrays are
/// written inline (ASCII) or referenced by offset into the appended data (binary); `save` writes
/// it.
class VtkXmlFile {
 public:
  /// Starts a `<VTKFile type="...">` (e.g. "PolyData", "RectilinearGrid") in `format`.
  VtkXmlFile(VtkFormat format, std::string_view type);

  /// Opens an element; `start_tag` is its whole start tag, e.g. `<Piece NumberOfPoints="3">`.
  void open(std::string_view start_tag);
  /// Closes the element `name` opened last.
  void close(std::string_view name);

  /// A Float64 DataArray of `values.size() / components` tuples.
  void array(std::string_view name, std::span<const double> values, int components = 1);
  /// An Int64 DataArray.
  void array(std::string_view name, std::span<const std::int64_t> values, int components = 1);
  /// An Int32 DataArray.
  void array(std::string_view name, std::span<const std::int32_t> values, int components = 1);

  /// Writes the file to `path` (through `path.tmp` and a rename); throws pebsim::Error on failure.
  void save(const std::string& path) const;

 private:
  template <typename T>
  void add_array(std::string_view type, std::string_view name, std::span<const T> values,
                 int components);
  void line(std::string_view text);
  void append_compressed(const unsigned char* bytes, std::size_t size);

  VtkFormat format_;
  std::string xml_;
  std::string appended_;  ///< binary: the bytes after `_` in <AppendedData>
  int depth_ = 1;
};

}  // namespace pebsim::io
