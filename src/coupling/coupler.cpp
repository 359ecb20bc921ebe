#include "coupling/coupler.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/binary_io.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "core/timer.hpp"
#include "fluid/energy.hpp"

namespace pebsim::coupling {

namespace {
constexpr std::uint64_t state_magic = 0x32504f4342455050ULL;  // "PPEBCOP2"

double max_abs_change(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  double m = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) m = std::max(m, std::abs(a[k] - b[k]));
  return m;
}
}  // namespace

Coupler::Coupler(fluid::Grid grid, fluid::FluidSettings fluid, CouplingSettings settings)
    : grid_(std::move(grid)), fluid_(std::move(fluid)), settings_(settings) {
  if (settings_.exchange_interval < 1) fail("coupling: exchange_interval must be at least 1");
  if (!(settings_.min_porosity > 0.0 && settings_.min_porosity < settings_.max_porosity &&
        settings_.max_porosity <= 1.0))
    fail("coupling: need 0 < min_porosity < max_porosity <= 1");
}

void Coupler::solve_fresh() {
  fluid::FluidSettings s = fluid_;
  if (!heat_) s.heat.enabled = false;  // the fill of heat_during_fill = false: flow alone
  solver_ = std::make_unique<fluid::FlowSolver>(grid_, s);
  solver_->set_porosity(porosity_, solid_fraction_);
  if (!cell_power_.empty()) solver_->set_power(cell_power_);
  solver_->set_pebble_velocity(velocity_r_, velocity_z_);
  solver_->set_pebble_diameter(diameter_);
}

std::vector<double> Coupler::cell_diameters() const {
  if (!settings_.cell_sauter_diameter) return {};
  std::vector<double> d = map_.sauter_diameter;
  for (double& x : d)
    if (!(x > 0.0)) x = fluid_.pebble.diameter;  // no pebbles: [fluid] pebble_diameter
  return d;
}

void Coupler::map_pebble_power(const dem::ParticleSet& p) {
  if (power_by_id_.empty()) return;
  pebble_power_.assign(p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] >= 0 && static_cast<std::size_t>(p.id[i]) < power_by_id_.size())
      pebble_power_[i] = power_by_id_[p.id[i]];
  cell_power_ = cell_power(map_, pebble_power_);
}

ExchangeReport Coupler::exchange(dem::DemSystem& sys, FieldUpdate update, double time_step) {
  if (update == FieldUpdate::advance && !(time_step >= 0.0))
    throw std::logic_error("Coupler::exchange: advance needs a time step >= 0");
  Timer timer;
  ExchangeReport r;
  auto& p = sys.particles();
  map_ = map_pebbles(grid_, p, settings_.min_porosity, settings_.max_porosity);
  porosity_ = map_.porosity;
  solid_fraction_ = map_.solid_fraction;
  velocity_r_ = map_.pebble_velocity_r;
  velocity_z_ = map_.pebble_velocity_z;
  diameter_ = cell_diameters();
  const bool books = settings_.mode == CouplingSettings::Mode::transient;
  map_pebble_power(p);
  if (books && solver_) count_inserted(p);
  if (update == FieldUpdate::steady || !solver_) {
    solve_fresh();
    r.solve = solver_->solve_steady();
    if (books) start_books(p);
  } else if (update == FieldUpdate::advance && time_step > 0.0) {
    r.solve = advance(p, time_step, books);
  }
  const auto& f = solver_->fields();
  const FluidForces ff =
      fluid_forces(map_, p, f, pebble_drag_coefficients(map_, f, fluid_, settings_.min_porosity));
  // The pressure force is held; the drag K_i (U_i - v_i) is re-evaluated every DEM step from the
  // pebble's current velocity (implicit in the kicks). The contacts of this step stay as they are.
  for (std::size_t i = 0; i < p.size(); ++i)
    if (ff.drag_coefficient[i] > 0.0)
      r.min_drag_relaxation_time_s =
          std::min(r.min_drag_relaxation_time_s, 1.0 / (p.inv_mass[i] * ff.drag_coefficient[i]));
  sys.set_external_forces(ff.pressure);
  sys.set_drag(ff.drag_coefficient, ff.drag_velocity);

  double solid = 0.0, pebbles = 0.0;
  for (double v : map_.solid_volume) solid += v;
  for (double a : p.radius) pebbles += sphere_volume(a);
  r.solid_volume_relative_error = pebbles > 0.0 ? std::abs(solid - pebbles) / pebbles : 0.0;
  r.clamped_cells = map_.clamped_cells;
  const double dp = solver_->summary().pressure_drop_pa;
  r.max_porosity_change = max_abs_change(porosity_, last_porosity_);
  r.max_temperature_change = max_abs_change(f.solid_temperature, last_temperature_);
  r.pressure_drop_change =
      index_ == 0 ? std::numeric_limits<double>::infinity()
                  : std::abs(dp - last_pressure_drop_) / std::max(std::abs(dp), 1e-300);
  last_porosity_ = porosity_;
  last_temperature_ = f.solid_temperature;
  last_pressure_drop_ = dp;
  r.index = ++index_;
  r.wall_time_s = timer.seconds();
  return r;
}

void Coupler::start_books(const dem::ParticleSet& p) {
  pebble_heat_.clear();
  books_ = {};
  inserted_volume_.clear();
  inserted_ids_.clear();
  step_store_.reset();
  if (!store_) {
    distribute_solid_heat(p);
    return;
  }
  start_profiles(p, store_->powers(p, map_, solver_->fields()), true);
  books_.pebbles_j = 0.0;
  for (const std::int64_t id : p.id)
    books_.pebbles_j += pebble_heat_[id] = store_->heat(id, fluid_.flow.inlet_temperature);
}

fluid::SolveReport Coupler::advance(const dem::ParticleSet& p, double time_step, bool books) {
  if (books) set_old_level_with_inserted();
  solver_->set_porosity(porosity_, solid_fraction_);
  if (!cell_power_.empty()) solver_->set_power(cell_power_);
  solver_->set_pebble_velocity(velocity_r_, velocity_z_);
  solver_->set_pebble_diameter(diameter_);
  std::unique_ptr<ProfileSolidStore> profiles;
  if (books && store_) {  // the step's power; new pebbles start at the old level's T_s
    std::vector<double> power = store_->powers(p, map_, solver_->fields());
    start_profiles(p, power, false);
    profiles =
        std::make_unique<ProfileSolidStore>(*store_, map_, p, std::move(power), time_step,
                                            fluid_.flow.inlet_temperature, grid_.cell_count());
  }
  if (books) solver_->set_old_solid_energy(mapped_solid_heat(p));
  // Kept from here on: the solver's books refer to it, also after a step that failed.
  step_store_ = std::move(profiles);
  solver_->set_solid_store(step_store_.get());
  fluid::SolveReport r = solver_->step(time_step);
  if (step_store_)
    step_profiles(p, *step_store_, time_step);
  else if (books)
    distribute_solid_heat(p);
  return r;
}

void Coupler::count_inserted(const dem::ParticleSet& p) {
  inserted_volume_.resize(static_cast<std::size_t>(grid_.cell_count()), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (pebble_heat_.count(p.id[i]) || !inserted_ids_.insert(p.id[i]).second) continue;
    for (auto k = map_.offset[i]; k < map_.offset[i + 1]; ++k)
      inserted_volume_[map_.cell[k]] += map_.volume[k];
  }
}

void Coupler::set_old_level_with_inserted() {
  if (inserted_ids_.empty()) return;
  // The fields still hold the last solve's porosity and solid fraction (set_porosity comes next).
  const fluid::Fields& f = solver_->fields();
  std::vector<double> porosity = f.porosity, solid = f.solid_fraction;
  if (solid.empty())
    for (std::size_t c = 0; c < porosity.size(); ++c) solid.push_back(1.0 - porosity[c]);
  const double t_in = fluid_.flow.inlet_temperature;
  for (int c = 0; c < grid_.cell_count(); ++c) {
    const double v = inserted_volume_[static_cast<std::size_t>(c)];
    if (!(v > 0.0) || !grid_.active(c)) continue;
    solid[c] += v / grid_.volume(c);
    const double eps = std::clamp(1.0 - solid[c], settings_.min_porosity, settings_.max_porosity);
    const fluid::CoolantState s = fluid_.coolant.at(f.fluid_temperature[c]);
    books_.displaced_fluid_j += (porosity[c] - eps) * s.density * s.specific_heat *
                                (f.fluid_temperature[c] - t_in) * grid_.volume(c);
    porosity[c] = eps;
  }
  solver_->set_old_porosity(std::move(porosity), std::move(solid));
  inserted_volume_.assign(inserted_volume_.size(), 0.0);
  inserted_ids_.clear();
}

void Coupler::start_profiles(const dem::ParticleSet& p, const std::vector<double>& power,
                             bool all) {
  const std::vector<double> surface = pebble_temperatures(map_, solver_->fields());
  store_->start(p.id, surface, power, all);
}

void Coupler::step_profiles(const dem::ParticleSet& p, const ProfileSolidStore& store, double dt) {
  const fluid::Fields& f = solver_->fields();  // the new level
  store_->step(store.ids(), store.surfaces(f), store.power(), dt);
  const double t_in = fluid_.flow.inlet_temperature;
  for (const std::int64_t id : store.ids()) pebble_heat_[id] = store_->heat(id, t_in);
  books_.pebbles_j = 0.0;
  for (const std::int64_t id : p.id) books_.pebbles_j += pebble_heat_.at(id);
}

double Coupler::pebble_heat(std::int64_t id) const {
  const auto it = pebble_heat_.find(id);
  return it == pebble_heat_.end() ? 0.0 : it->second;
}

std::vector<double> Coupler::mapped_solid_heat(const dem::ParticleSet& p) {
  const fluid::Fields& f = solver_->fields();  // still the old level
  const double t_in = fluid_.flow.inlet_temperature;
  std::vector<double> heat(static_cast<std::size_t>(grid_.cell_count()), 0.0);
  std::unordered_map<std::int64_t, double> kept;
  kept.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto b = map_.offset[i], e = map_.offset[i + 1];
    // By heat weights (cell_map.hpp): a sliver in a cell without a solid phase takes no heat;
    // a lone pebble (no cell with one) keeps its heat out of the solve until it meets the bed.
    const double weight = heat_volume(map_, i);
    double q = 0.0;
    if (const auto it = pebble_heat_.find(p.id[i]); it != pebble_heat_.end()) {
      q = it->second;
    } else if (store_) {  // new since the last solve: its profile, started at the old T_s
      q = store_->heat(p.id[i], t_in);
      books_.inserted_j += q;
    } else {  // new since the last solve: the heat of its cells' solid at the old T_s
      for (auto k = b; k < e; ++k)
        q += map_.volume[k] * fluid_.pebble.density *
             fluid::solid_enthalpy(fluid_.pebble, f.solid_temperature[map_.cell[k]], t_in);
      books_.inserted_j += q;
    }
    kept[p.id[i]] = q;
    if (weight > 0.0)
      for (auto k = b; k < e; ++k) heat[map_.cell[k]] += q * heat_weight(map_, k) / weight;
  }
  for (const auto& [id, q] : pebble_heat_)
    if (!kept.count(id)) books_.removed_j += q;
  pebble_heat_ = std::move(kept);
  return heat;
}

void Coupler::distribute_solid_heat(const dem::ParticleSet& p) {
  // A cell with a solid phase holds pebble volume, and its heat weights sum to it; a cell
  // without one stores no solid heat (the solver's solid_fraction is the map's).
  const std::vector<double> solid = solver_->stored_heat().solid;
  const fluid::Fields& f = solver_->fields();  // the new level (T_s = T_f without a solid phase)
  const double t_in = fluid_.flow.inlet_temperature;
  books_.pebbles_j = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto [it, fresh] = pebble_heat_.try_emplace(p.id[i], 0.0);
    double& q = it->second;
    const auto b = map_.offset[i], e = map_.offset[i + 1];
    if (heat_volume(map_, i) > 0.0) {
      q = 0.0;
      for (auto k = b; k < e; ++k)  // a piece without weight (no solid phase there) adds nothing:
        if (const double w = heat_weight(map_, k); w > 0.0)  // its cell may hold no solid at all
          q += solid[map_.cell[k]] * w / map_.solid_volume[map_.cell[k]];
    } else if (fresh) {  // a lone pebble at the first solve: at its coolant's temperature
      for (auto k = b; k < e; ++k)
        q += map_.volume[k] * fluid_.pebble.density *
             fluid::solid_enthalpy(fluid_.pebble, f.solid_temperature[map_.cell[k]], t_in);
    }  // else a lone pebble keeps its heat
    books_.pebbles_j += q;
  }
}

void Coupler::write_state(std::ostream& os) const {
  binary::write(os, state_magic);
  binary::write(os, index_);
  binary::write(os, static_cast<std::uint8_t>(solver_ != nullptr));
  binary::write(os, porosity_);
  binary::write(os, solid_fraction_);
  binary::write(os, velocity_r_);
  binary::write(os, velocity_z_);
  binary::write(os, last_porosity_);
  binary::write(os, last_temperature_);
  binary::write(os, last_pressure_drop_);
  binary::write(os, cell_power_);
  if (settings_.cell_sauter_diameter) binary::write(os, diameter_);  // kinds of unlike radii
}

void Coupler::read_state(std::istream& is, const dem::ParticleSet* particles) {
  // Read into locals and check against the grid before anything changes.
  std::uint64_t magic = 0;
  binary::read(is, magic);
  if (magic != state_magic)
    fail("checkpoint is corrupt: not a pebsim coupling state (bad magic number)");
  std::int64_t index = 0;
  std::uint8_t solved = 0;
  std::vector<double> porosity, solid_fraction, velocity_r, velocity_z, last_porosity,
      last_temperature, cell_power;
  double last_pressure_drop = 0.0;
  binary::read(is, index);
  binary::read(is, solved);
  binary::read(is, porosity);
  binary::read(is, solid_fraction);
  binary::read(is, velocity_r);
  binary::read(is, velocity_z);
  binary::read(is, last_porosity);
  binary::read(is, last_temperature);
  binary::read(is, last_pressure_drop);
  binary::read(is, cell_power);
  std::vector<double> diameter;
  if (settings_.cell_sauter_diameter) binary::read(is, diameter);
  if (index < 0) fail("checkpoint is corrupt: exchange count {} is negative", index);
  if (solved > 1) fail("checkpoint is corrupt: solved flag {} is neither 0 nor 1", solved);
  if ((solved != 0) != (index > 0))
    fail("checkpoint is corrupt: {} exchanges but the fields are {}", index,
         solved ? "solved" : "not solved");
  const auto nc = static_cast<std::size_t>(grid_.cell_count());
  const std::size_t want = solved ? nc : 0;
  for (const auto* v :
       {&porosity, &solid_fraction, &velocity_r, &velocity_z, &last_porosity, &last_temperature})
    if (v->size() != want)
      fail("checkpoint is corrupt: a coupling array has {} cells, the grid {}", v->size(), want);
  for (const auto* v : {&porosity, &last_porosity})
    for (const double e : *v)
      if (!(e >= 0.0 && e <= 1.0)) fail("checkpoint is corrupt: porosity {} outside [0, 1]", e);
  for (const double s : solid_fraction)  // above 1 where overlapping pebbles fill a small cell
    if (!(s >= 0.0 && std::isfinite(s))) fail("checkpoint is corrupt: solid fraction {}", s);
  if (cell_power.empty() != (power_by_id_.empty() || !solved))
    fail(
        "checkpoint does not match the case: it was written {} a [fuel] pebble_power file; "
        "restart with the case that wrote it",
        cell_power.empty() ? "without" : "with");
  if (!cell_power.empty() && cell_power.size() != nc)
    fail("checkpoint is corrupt: {} cell powers for {} cells", cell_power.size(), nc);
  for (const double q : cell_power)
    if (!(q >= 0.0 && std::isfinite(q))) fail("checkpoint is corrupt: cell power {} W", q);
  if (settings_.cell_sauter_diameter && diameter.size() != want)
    fail("checkpoint is corrupt: {} cell pebble diameters for {} cells", diameter.size(), want);
  for (const double d : diameter)
    if (!(d > 0.0 && std::isfinite(d))) fail("checkpoint is corrupt: pebble diameter {} m", d);
  for (const auto* v : {&velocity_r, &velocity_z, &last_temperature})
    for (const double x : *v)
      if (std::isnan(x)) fail("checkpoint is corrupt: a coupling value is NaN");
  if (!std::isfinite(last_pressure_drop))
    fail("checkpoint is corrupt: last pressure drop {} Pa is not finite", last_pressure_drop);
  if (solved && settings_.mode == CouplingSettings::Mode::transient)
    fail(
        "restart of a transient coupled run is not supported: the coolant solver's transient "
        "state cannot be checkpointed yet (steady runs restart bit for bit)");
  index_ = index;
  porosity_ = std::move(porosity);
  velocity_r_ = std::move(velocity_r);
  velocity_z_ = std::move(velocity_z);
  last_porosity_ = std::move(last_porosity);
  last_temperature_ = std::move(last_temperature);
  last_pressure_drop_ = last_pressure_drop;
  solid_fraction_ = std::move(solid_fraction);
  diameter_ = std::move(diameter);
  solver_.reset();
  if (particles) {  // the map of the bed now (not the exchange's if it moved since)
    map_ = map_pebbles(grid_, *particles, settings_.min_porosity, settings_.max_porosity);
    map_pebble_power(*particles);
  }
  cell_power_ = std::move(cell_power);  // the pebble powers' cell power, as the exchange mapped it
  if (!solved) return;
  solve_fresh();
  solver_->solve_steady();
}

}  // namespace pebsim::coupling
