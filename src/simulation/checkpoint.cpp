#include "simulation/checkpoint.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "core/binary_io.hpp"
#include "core/crc32.hpp"
#include "core/error.hpp"
#include "core/kind_draw.hpp"
#include "dem/contact_law.hpp"
#include "fluid/models.hpp"

namespace pebsim::simulation {

namespace fs = std::filesystem;

namespace {

constexpr std::uint64_t run_magic = 0x314e555242455050ULL;      // "PPEBRUN1"
constexpr std::uint64_t old_dem_magic = 0x31454d4442455050ULL;  // "PPEBDEM1": format 1's start
constexpr std::string_view corrupt_prefix = "checkpoint is corrupt: ";
constexpr const char* fix_corrupt =
    "restart from an intact checkpoint or run the case from the start";

void write_atomic(const fs::path& path, const std::string& bytes) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream os(tmp, std::ios::binary);
    if (!os) fail("cannot write '{}' (is the output folder writable?)", tmp.string());
    os.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!os) fail("cannot write '{}' (is the disk full?)", tmp.string());
  }
  fs::rename(tmp, path);
}

std::string read_all(const fs::path& path) {
  std::ifstream is(path, std::ios::binary);
  if (!is)
    fail("cannot read checkpoint '{}' (is it a folder written by a coupled pebsim run?)",
         path.string());
  std::ostringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

template <typename T>
T load(std::string_view bytes, std::size_t at) {
  T v;
  std::memcpy(&v, bytes.data() + at, sizeof(T));
  return v;
}
template <typename T>
void store(std::string& bytes, const T& v) {
  bytes.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

/// Runs `parse`; a "checkpoint is corrupt: ..." from it becomes one naming `path`.
template <typename Parse>
void parse_file(const fs::path& path, Parse&& parse) {
  try {
    parse();
  } catch (const Error& e) {
    const std::string what = e.what();
    if (what.rfind(corrupt_prefix, 0) != 0) throw;
    fail("checkpoint '{}' is corrupt: {}; {}", path.string(), what.substr(corrupt_prefix.size()),
         fix_corrupt);
  }
}

std::string phase_name(Phase p) {
  return p == Phase::fill ? "fill" : p == Phase::pack ? "pack" : "done";
}

}  // namespace

namespace checkpoint_format {

std::string hex(std::uint32_t crc) {
  return fmt::format("{:08x}", crc);
}

std::string seal(std::string_view kind, const std::string& payload) {
  std::string h;
  h.append(magic);
  store(h, version);
  h.append(kind.substr(0, 4));
  store(h, static_cast<std::uint64_t>(payload.size()));
  store(h, crc32(payload));
  store(h, crc32(h));
  return h + payload;
}

std::string unseal(const std::string& bytes, const std::string& path, std::string_view kind) {
  auto corrupt = [&](const std::string& what) {
    fail("checkpoint '{}' is corrupt: {}; {}", path, what, fix_corrupt);
  };
  if (bytes.size() >= 8 && load<std::uint64_t>(bytes, 0) == old_dem_magic)
    fail(
        "checkpoint '{}' is in format version 1 (an older pebsim, without checksums); this "
        "pebsim reads format version {} only: run the case from the start",
        path, version);
  if (bytes.size() < header_bytes)
    corrupt(fmt::format("{} bytes, shorter than the {}-byte header (truncated)", bytes.size(),
                        header_bytes));
  if (std::string_view(bytes).substr(0, magic.size()) != magic)
    corrupt("it does not start with pebsim's checkpoint magic \"PEBSIMCP\"");
  if (crc32(std::string_view(bytes).substr(0, 28)) != load<std::uint32_t>(bytes, 28))
    corrupt("header checksum mismatch");
  const auto v = load<std::uint32_t>(bytes, 8);
  if (v != version)
    fail(
        "checkpoint '{}' is in format version {}; this pebsim reads format version {} only: "
        "restart it with the pebsim that wrote it, or run the case from the start",
        path, v, version);
  if (std::string_view(bytes).substr(12, 4) != kind)
    corrupt(fmt::format("it holds a '{}' state, not '{}'", std::string_view(bytes).substr(12, 4),
                        kind));
  const auto length = load<std::uint64_t>(bytes, 16);
  if (length != bytes.size() - header_bytes)
    corrupt(fmt::format("{} payload bytes where the header says {} (truncated or extended)",
                        bytes.size() - header_bytes, length));
  std::string payload = bytes.substr(header_bytes);
  const auto crc = crc32(payload);
  if (crc != load<std::uint32_t>(bytes, 24))
    corrupt(fmt::format("CRC-32 {} where the header says {} (damaged content)", hex(crc),
                        hex(load<std::uint32_t>(bytes, 24))));
  return payload;
}

std::string json_checksum(nlohmann::json j) {
  j.erase("checksum");
  return hex(crc32(j.dump()));
}

}  // namespace checkpoint_format

namespace {

/// The steady test's window after the coupler's state: a u64 count, then per snapshot its
/// time, kinetic energy, porosity, solid temperature and pressure drop.
void write_window(std::ostream& os, const std::deque<FieldSnapshot>& window) {
  binary::write(os, static_cast<std::uint64_t>(window.size()));
  for (const FieldSnapshot& s : window) {
    binary::write(os, s.time);
    binary::write(os, s.kinetic_energy_per_pebble);
    binary::write(os, s.porosity);
    binary::write(os, s.solid_temperature);
    binary::write(os, s.pressure_drop);
  }
}

std::deque<FieldSnapshot> read_window(std::istream& is, int cells) {
  std::uint64_t n = 0;
  binary::read(is, n);
  if (n > 100000) fail("{}the steady-state window holds {} exchanges", corrupt_prefix, n);
  std::deque<FieldSnapshot> window;
  for (std::uint64_t k = 0; k < n; ++k) {
    FieldSnapshot s;
    binary::read(is, s.time);
    binary::read(is, s.kinetic_energy_per_pebble);
    binary::read(is, s.porosity);
    binary::read(is, s.solid_temperature);
    binary::read(is, s.pressure_drop);
    const auto nc = static_cast<std::size_t>(cells);
    if (!(std::isfinite(s.time) && s.time >= 0.0 && s.kinetic_energy_per_pebble >= 0.0 &&
          std::isfinite(s.pressure_drop) && s.porosity.size() == nc &&
          s.solid_temperature.size() == nc))
      fail(
          "{}steady-state window entry {} (t = {} s, kinetic energy {} J, {} and {} cells of "
          "a {}-cell grid)",
          corrupt_prefix, k, s.time, s.kinetic_energy_per_pebble, s.porosity.size(),
          s.solid_temperature.size(), cells);
    for (const double e : s.porosity)
      if (!(e >= 0.0 && e <= 1.0))
        fail("{}steady-state window porosity {} outside [0, 1]", corrupt_prefix, e);
    window.push_back(std::move(s));
  }
  return window;
}

}  // namespace

Checkpoint::Checkpoint(const io::DemCase& dem, const fluid::FluidSettings& fluid,
                       const io::CouplingConfig& coupling, std::string case_path)
    : pebble_count_(dem.pebble_count),
      pebble_(dem.pebble),
      case_path_(std::move(case_path)),
      fingerprint_(physics_fingerprint(dem, fluid, coupling)) {}

void Checkpoint::set_pebble_power(const std::vector<double>& power_by_id) {
  add_pebble_power(fingerprint_, power_by_id);
}

void Checkpoint::set_fuel_kinds(const fuel::FuelSettings& fuel) {
  add_fuel_kinds(fingerprint_, fuel);
}

void Checkpoint::write(const fs::path& dir, const dem::DemSystem& sys, const coupling::Coupler& cp,
                       const RunState& st) const {
  namespace cf = checkpoint_format;
  std::string dem_bytes, coupling_bytes;
  {
    std::ostringstream os;
    sys.write_state(os);
    dem_bytes = cf::seal(cf::dem_kind, os.str());
  }
  {
    std::ostringstream os;
    binary::write(os, run_magic);
    binary::write(os, st.phase);
    binary::write(os, st.next_insert_step);
    binary::write(os, st.empty_batches);
    binary::write(os, st.calm_exchanges);
    binary::write(os, st.last_exchange_time);
    std::ostringstream rng;
    rng << st.rng;
    const std::string r = rng.str();
    binary::write(os, std::vector<char>(r.begin(), r.end()));
    binary::write(os, static_cast<std::uint8_t>(st.heat_on));
    cp.write_state(os);
    write_window(os, st.window);
    coupling_bytes = cf::seal(cf::coupling_kind, os.str());
  }
  // The binaries first, the index last: a crash in between leaves an index whose checksums do
  // not match, which the next restart reports instead of mixing two checkpoints.
  write_atomic(dir / "checkpoint.dem", dem_bytes);
  write_atomic(dir / "checkpoint.coupling", coupling_bytes);
  nlohmann::json j;
  j["format"] = "pebsim coupled-run checkpoint";
  j["format_version"] = cf::version;
  j["case_file"] = case_path_;
  j["dem_steps"] = sys.steps();
  j["simulated_time_s"] = sys.time();
  j["pebbles"] = sys.particles().size();
  j["exchanges"] = cp.exchanges();
  j["phase"] = phase_name(st.phase);
  j["files"] = nlohmann::json::array();
  for (const auto& [name, bytes] :
       {std::pair<std::string, const std::string*>{"checkpoint.dem", &dem_bytes},
        {"checkpoint.coupling", &coupling_bytes}})
    j["files"].push_back(
        {{"name", name}, {"bytes", bytes->size()}, {"crc32", cf::hex(crc32(*bytes))}});
  j["fingerprint"] = fingerprint_;
  j["fingerprint_crc32"] = cf::hex(crc32(fingerprint_.dump()));
  j["checksum"] = cf::json_checksum(j);
  write_atomic(dir / "checkpoint.json", j.dump(2) + "\n");
}

void Checkpoint::verify(const fs::path& dir, const nlohmann::json& j,
                        std::map<std::string, std::string>& payload) const {
  namespace cf = checkpoint_format;
  const fs::path index_path = dir / "checkpoint.json";
  auto corrupt = [&](const fs::path& p, const std::string& what) {
    fail("checkpoint '{}' is corrupt: {}; {}", p.string(), what, fix_corrupt);
  };
  // 1. The index: parses, has this format version, its checksum holds.
  if (j.is_discarded() || !j.is_object()) corrupt(index_path, "not a JSON object");
  if (!j.contains("format_version")) {
    // Format 1 had no version; its checkpoint.dem starts with the DEM state's own magic.
    cf::unseal(read_all(dir / "checkpoint.dem"), (dir / "checkpoint.dem").string(), cf::dem_kind);
    corrupt(index_path, "no \"format_version\"");
  }
  if (!j["format_version"].is_number_unsigned() ||
      j["format_version"].get<std::uint64_t>() != cf::version)
    fail(
        "checkpoint '{}' is in format version {}; this pebsim reads format version {} only: "
        "restart it with the pebsim that wrote it, or run the case from the start",
        index_path.string(), j["format_version"].dump(), cf::version);
  if (!j.contains("checksum") || !j["checksum"].is_string() ||
      j["checksum"].get<std::string>() != cf::json_checksum(j))
    corrupt(index_path, "its \"checksum\" does not match its content (damaged or edited)");
  if (!j.contains("files") || !j["files"].is_array() || !j.contains("fingerprint") ||
      !j["fingerprint"].is_object())
    corrupt(index_path, "no \"files\" list or \"fingerprint\"");

  // 2. The files: the sizes and CRC-32s the index lists, then each file's own header.
  for (const auto& [name, kind] :
       {std::pair<std::string, std::string_view>{"checkpoint.dem", cf::dem_kind},
        {"checkpoint.coupling", cf::coupling_kind}}) {
    const fs::path p = dir / name;
    const std::string bytes = read_all(p);
    const nlohmann::json* entry = nullptr;
    for (const auto& e : j["files"])
      if (e.is_object() && e.value("name", "") == name) entry = &e;
    if (!entry) corrupt(index_path, fmt::format("'{}' is not in its \"files\" list", name));
    const std::string crc = cf::hex(crc32(bytes));
    const auto listed_bytes = entry->value("bytes", std::uint64_t{0});
    const auto listed_crc = entry->value("crc32", std::string("?"));
    if (listed_bytes != bytes.size() || listed_crc != crc)
      corrupt(p, fmt::format("{} bytes with CRC-32 {}, checkpoint.json lists {} bytes with {} "
                             "(damaged, or files of different checkpoints)",
                             bytes.size(), crc, listed_bytes, listed_crc));
    payload[name] = cf::unseal(bytes, p.string(), kind);
  }

  // 3. The case: the physics must be the checkpoint's.
  const nlohmann::json& stored = j["fingerprint"];
  if (j.value("fingerprint_crc32", "") != cf::hex(crc32(stored.dump())))
    corrupt(index_path, "its \"fingerprint_crc32\" does not match the fingerprint");
  if (stored != fingerprint_)
    fail(
        "checkpoint '{}' was written for a different case: {}; restart needs the case the "
        "checkpoint was written with (a restart may change only output, stop and convergence "
        "settings: docs/reliability.md)",
        dir.string(), fingerprint_differences(stored, fingerprint_));
}

bool Checkpoint::fits_the_case(std::int64_t id, double radius, double density) const {
  double r = pebble_.radius, rho = pebble_.density;
  if (!pebble_.kinds.empty()) {  // the pebble's kind, drawn from its id (docs/dem.md)
    const auto& kind =
        pebble_.kinds[draw_kind(id, pebble_.kind_seed, pebble_.fractions, pebble_.counts)];
    r = kind.radius, rho = kind.density;
  }
  const double r_lo = r * (1.0 - pebble_.radius_spread) * (1.0 - 1e-12);
  const double r_hi = r * (1.0 + pebble_.radius_spread) * (1.0 + 1e-12);
  return radius >= r_lo && radius <= r_hi && density == rho;
}

void Checkpoint::read(const fs::path& dir, dem::DemSystem& sys, coupling::Coupler& cp,
                      RunState& st) const {
  // 1.-3. Verify everything before parsing a byte of the states.
  const fs::path index_path = dir / "checkpoint.json";
  const std::string index_text = read_all(index_path);
  const nlohmann::json j = nlohmann::json::parse(index_text, nullptr, false);
  std::map<std::string, std::string> payload;
  try {
    verify(dir, j, payload);
  } catch (const nlohmann::json::exception& e) {
    fail("checkpoint '{}' is corrupt: unexpected content ({}); {}", index_path.string(), e.what(),
         fix_corrupt);
  }

  // 4. Parse, checking every value.
  parse_file(dir / "checkpoint.dem", [&] {
    std::istringstream is(payload["checkpoint.dem"]);
    sys.read_state(is);
    if (is.peek() != std::char_traits<char>::eof())
      fail("{}bytes left over after the DEM state", corrupt_prefix);
    const auto& P = sys.particles();
    for (std::size_t i = 0; i < P.size(); ++i)
      if (!fits_the_case(P.id[i], P.radius[i], P.density[i]))
        fail("{}pebble id {} has radius {} m and density {} kg/m^3, outside the case's",
             corrupt_prefix, P.id[i], P.radius[i], P.density[i]);
  });
  parse_file(dir / "checkpoint.coupling", [&] {
    std::istringstream is(payload["checkpoint.coupling"]);
    std::uint64_t magic = 0;
    binary::read(is, magic);
    if (magic != run_magic) fail("{}not a coupled-run state (bad magic number)", corrupt_prefix);
    std::uint8_t phase = 0;
    RunState s;
    binary::read(is, phase);
    binary::read(is, s.next_insert_step);
    binary::read(is, s.empty_batches);
    binary::read(is, s.calm_exchanges);
    binary::read(is, s.last_exchange_time);
    if (phase > static_cast<std::uint8_t>(Phase::done))
      fail("{}phase {} is none of fill (0), pack (1), done (2)", corrupt_prefix, phase);
    s.phase = static_cast<Phase>(phase);
    if (s.next_insert_step < 0 || s.empty_batches < 0 || s.empty_batches > 1000 ||
        s.calm_exchanges < 0)
      fail("{}next insertion at step {}, {} empty batches, {} calm exchanges", corrupt_prefix,
           s.next_insert_step, s.empty_batches, s.calm_exchanges);
    if (!(std::isfinite(s.last_exchange_time) && s.last_exchange_time >= 0.0 &&
          s.last_exchange_time <= sys.time()))
      fail("{}last exchange at t = {} s, the DEM clock is at {} s", corrupt_prefix,
           s.last_exchange_time, sys.time());
    std::vector<char> r;
    binary::read(is, r);
    std::istringstream rng(std::string(r.begin(), r.end()));
    rng >> s.rng;
    if (!rng || !(rng >> std::ws).eof())
      fail("{}the insertion random generator's state does not parse", corrupt_prefix);
    std::uint8_t heat_on = 1;
    binary::read(is, heat_on);
    if (heat_on > 1) fail("{}heat flag {} is not 0 or 1", corrupt_prefix, int(heat_on));
    s.heat_on = heat_on == 1;
    cp.set_heat(s.heat_on);  // the fields are re-solved as they were written
    cp.read_state(is, &sys.particles());
    s.window = read_window(is, cp.grid().cell_count());
    if (is.peek() != std::char_traits<char>::eof())
      fail("{}bytes left over after the coupling state", corrupt_prefix);
    // The scheduler against the pebbles: filling until the count is reached, then all in.
    const auto n = static_cast<std::int64_t>(sys.particles().size());
    if (s.phase == Phase::fill ? n >= pebble_count_ : n != pebble_count_)
      fail("{}{} of the case's {} pebbles in phase '{}'", corrupt_prefix, n, pebble_count_,
           phase_name(s.phase));
    st = std::move(s);
  });
  // A completed run's checkpoint has nothing left to resume (its loop would never test
  // convergence again and run on to dem.settle.max_time).
  if (st.phase == Phase::done)
    fail(
        "checkpoint '{}' is of a completed run (step {}): there is nothing to resume; run the "
        "case without --restart, or restart from a checkpoint of an unfinished run",
        dir.string(), sys.steps());
}

}  // namespace pebsim::simulation
