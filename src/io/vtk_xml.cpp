#include "io/vtk_xml.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <bit>
#include <filesystem>
#include <fstream>
#include <type_traits>

#include "core/error.hpp"

namespace pebsim::io {

const NamedChoices<VtkFormat>& vtk_formats() {
  static const NamedChoices<VtkFormat> c{
      "VTK format", {{VtkFormat::binary, "binary"}, {VtkFormat::ascii, "ascii"}}};
  return c;
}

const std::vector<std::string>& vtk_format_names() {
  return vtk_formats().names();
}

std::string_view vtk_format_name(VtkFormat format) {
  return vtk_formats().name(format);
}

VtkFormat vtk_format_from_name(std::string_view name) {
  return vtk_formats().from_name(name);
}

namespace {

constexpr const char* byte_order =
    std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";

template <typename T>
std::string ascii_value(T v) {
  if constexpr (std::is_floating_point_v<T>)
    return fmt::format("{:.9g}", v);
  else
    return fmt::format("{}", v);
}

}  // namespace

VtkXmlFile::VtkXmlFile(VtkFormat format, std::string_view type) : format_(format) {
  xml_ = "<?xml version=\"1.0\"?>\n";
  if (format_ == VtkFormat::binary)
    xml_ += fmt::format(
        "<VTKFile type=\"{}\" version=\"1.0\" byte_order=\"{}\" header_type=\"UInt64\" "
        "compressor=\"vtkZLibDataCompressor\">\n",
        type, byte_order);
  else
    xml_ +=
        fmt::format("<VTKFile type=\"{}\" version=\"0.1\" byte_order=\"{}\">\n", type, byte_order);
}

void VtkXmlFile::line(std::string_view text) {
  xml_.append(2 * static_cast<std::size_t>(depth_), ' ');
  xml_ += text;
  xml_ += '\n';
}

void VtkXmlFile::open(std::string_view start_tag) {
  line(start_tag);
  ++depth_;
}

void VtkXmlFile::close(std::string_view name) {
  --depth_;
  line(fmt::format("</{}>", name));
}

void VtkXmlFile::array(std::string_view name, std::span<const double> values, int components) {
  add_array("Float64", name, values, components);
}
void VtkXmlFile::array(std::string_view name, std::span<const std::int64_t> values,
                       int components) {
  add_array("Int64", name, values, components);
}
void VtkXmlFile::array(std::string_view name, std::span<const std::int32_t> values,
                       int components) {
  add_array("Int32", name, values, components);
}

template <typename T>
void VtkXmlFile::add_array(std::string_view type, std::string_view name, std::span<const T> values,
                           int components) {
  const auto k = static_cast<std::size_t>(components);
  if (components < 1 || values.size() % k != 0)
    fail("VTK array '{}': {} values are not a whole number of {}-component tuples", name,
         values.size(), components);
  const std::string head = fmt::format(
      "<DataArray type=\"{}\" Name=\"{}\"{}", type, name,
      components > 1 ? fmt::format(" NumberOfComponents=\"{}\"", components) : std::string());
  if (format_ == VtkFormat::binary) {
    line(fmt::format("{} format=\"appended\" offset=\"{}\"/>", head, appended_.size()));
    append_compressed(reinterpret_cast<const unsigned char*>(values.data()),
                      values.size() * sizeof(T));
    return;
  }
  line(head + " format=\"ascii\">");
  std::string row;
  for (std::size_t t = 0; t < values.size(); t += k) {
    row.clear();  // one tuple a line, unindented: the text is most of the file
    for (std::size_t c = 0; c < k; ++c) {
      if (c) row += ' ';
      row += ascii_value(values[t + c]);
    }
    row += '\n';
    xml_ += row;
  }
  line("</DataArray>");
}

void VtkXmlFile::append_compressed(const unsigned char* bytes, std::size_t size) {
  // VTK's zlib block format: [nblocks, block size, last (partial) block size or 0, compressed size
  // of each block] as UInt64, then the compressed blocks one after another.
  const std::size_t blocks = (size + vtk_block_size - 1) / vtk_block_size;
  std::vector<std::uint64_t> header{blocks, vtk_block_size, size % vtk_block_size};
  std::string data;
  std::vector<Bytef> out(compressBound(vtk_block_size));
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t begin = b * vtk_block_size;
    const std::size_t n = std::min(vtk_block_size, size - begin);
    uLongf used = static_cast<uLongf>(out.size());
    const int rc = compress2(out.data(), &used, bytes + begin, static_cast<uLong>(n), Z_BEST_SPEED);
    if (rc != Z_OK) fail("zlib could not compress a VTK array block (error {})", rc);
    header.push_back(used);
    data.append(reinterpret_cast<const char*>(out.data()), used);
  }
  appended_.append(reinterpret_cast<const char*>(header.data()),
                   header.size() * sizeof(std::uint64_t));
  appended_ += data;
}

void VtkXmlFile::save(const std::string& path) const {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream os(tmp, std::ios::binary);
    if (!os) fail("cannot write '{}' (does the output folder exist and is it writable?)", tmp);
    os << xml_;
    if (format_ == VtkFormat::binary) {
      os << "  <AppendedData encoding=\"raw\">\n   _";
      os.write(appended_.data(), static_cast<std::streamsize>(appended_.size()));
      os << "\n  </AppendedData>\n";
    }
    os << "</VTKFile>\n";
    os.flush();
    if (!os) fail("cannot write '{}' (is the disk full?)", tmp);
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace pebsim::io
