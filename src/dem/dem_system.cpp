/// DemSystem: construction, configuration and the neighbour list (the sweep and the kicks are in
/// dem_sweep.cpp, the checkpoint in dem_state.cpp, the diagnostics in dem_diagnostics.cpp).
#include "dem/dem_system.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "core/error.hpp"
#include "dem/dem_error.hpp"

namespace pebsim::dem {

double rayleigh_time_step(double radius, double density, const Material& m) {
  const double shear_modulus = m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio));
  return pi * radius * std::sqrt(density / shear_modulus) / (0.1631 * m.poisson_ratio + 0.8766);
}

namespace {
Vec3 box_min_of(const geometry::Cavity& c, double margin) {
  const double r = c.side().r_max() + margin;
  return {-r, -r, c.z_bottom() - margin};
}
Vec3 box_max_of(const geometry::Cavity& c, double margin) {
  const double r = c.side().r_max() + margin;
  return {r, r, c.z_top() + margin};
}
}  // namespace

DemSystem::DemSystem(geometry::Cavity cavity, DemSettings settings, ParticleSet particles)
    : cavity_(std::move(cavity)),
      settings_(settings),
      particles_(std::move(particles)),
      pebble_law_(ContactLaw::make(settings.pebble_material, settings.pebble_material,
                                   settings.pebble_contact)),
      wall_law_(ContactLaw::make(settings.pebble_material, settings.wall_material,
                                 settings.wall_contact)),
      pebble_friction_(settings.pebble_contact.friction_table),
      wall_friction_(settings.wall_contact.friction_table),
      list_(settings.skin, box_min_of(cavity_, 0.1), box_max_of(cavity_, 0.1)) {
  if (friction_tabled()) {
    if (!(settings_.temperature > 0.0))
      throw std::invalid_argument("DemSystem: a friction table needs settings.temperature > 0");
    temperature_.assign(particles_.size(), settings_.temperature);
  }
  wall_feature_.assign(particles_.size() * max_wall_contacts, -1);
  wall_history_.assign(particles_.size() * max_wall_contacts, Vec3{});
  set_up_kinds();
  configure();
}

void DemSystem::set_up_kinds() {
  const auto& m = settings_.kind_materials;
  const auto& c = settings_.kind_contacts;
  if (!m.empty() && !c.empty() && m.size() != c.size())
    throw std::invalid_argument("DemSystem: kind_materials and kind_contacts differ in length");
  kinds_ = std::max<int>(1, static_cast<int>(std::max(m.size(), c.size())));
  if (kinds_ > 255) throw std::invalid_argument("DemSystem: at most 255 pebble kinds");
  for (std::uint8_t& k : particles_.kind)
    if (k >= kinds_) throw std::invalid_argument("DemSystem: a pebble's kind is not a kind");
  // Per-kind laws only where some kind's law differs from the single one: otherwise the single
  // laws (and the vector kernel) run exactly as without kinds.
  const Material& pm = settings_.pebble_material;
  const ContactSettings &pc = settings_.pebble_contact, &wc = settings_.wall_contact;
  per_kind_laws_ = false;
  for (const Material& k : m)
    per_kind_laws_ |= k.youngs_modulus != pm.youngs_modulus || k.poisson_ratio != pm.poisson_ratio;
  for (const KindContact& k : c)
    per_kind_laws_ |= k.restitution != pc.restitution || k.friction != pc.friction ||
                      k.wall_restitution != wc.restitution || k.wall_friction != wc.friction;
  for (const auto* pairs : {&settings_.restitution_pairs, &settings_.friction_pairs})
    for (const KindPairValue& v : *pairs) {
      if (v.a < 0 || v.b < 0 || v.a >= kinds_ || v.b >= kinds_ || v.a == v.b)
        throw std::invalid_argument("DemSystem: a kind pair value names no unlike pair of kinds");
      per_kind_laws_ |=
          v.value != (pairs == &settings_.friction_pairs ? pc.friction : pc.restitution);
    }
  if (!per_kind_laws_) return;
  pair_laws_.clear(), wall_laws_.clear();
  auto material = [&](int a) { return m.empty() ? pm : m[a]; };
  for (int a = 0; a < kinds_; ++a) {
    for (int b = 0; b < kinds_; ++b)
      pair_laws_.push_back(ContactLaw::make(material(a), material(b), kind_pair_settings(a, b)));
    wall_laws_.push_back(
        ContactLaw::make(material(a), settings_.wall_material, kind_wall_settings(a)));
  }
}

ContactSettings DemSystem::kind_pair_settings(int a, int b) const {
  ContactSettings s = settings_.pebble_contact;
  const auto& c = settings_.kind_contacts;
  if (!c.empty()) {
    const KindPairRule rule = settings_.kind_pair_rule;
    s.restitution = kind_pair_value(rule, c[a].restitution, c[b].restitution);
    s.friction = kind_pair_value(rule, c[a].friction, c[b].friction);
  }
  // The case's own value of this pair, a-b or b-a, in place of the rule.
  const auto given = [&](const std::vector<KindPairValue>& pairs, double& value) {
    for (const KindPairValue& v : pairs)
      if ((v.a == a && v.b == b) || (v.a == b && v.b == a)) value = v.value;
  };
  given(settings_.restitution_pairs, s.restitution);
  given(settings_.friction_pairs, s.friction);
  return s;
}

ContactSettings DemSystem::kind_wall_settings(int a) const {
  ContactSettings s = settings_.wall_contact;
  if (settings_.kind_contacts.empty()) return s;
  s.restitution = settings_.kind_contacts[a].wall_restitution;
  s.friction = settings_.kind_contacts[a].wall_friction;
  return s;
}

const ContactLaw& DemSystem::pair_law(int a, int b) const {
  return per_kind_laws_ ? pair_laws_[a * kinds_ + b] : pebble_law_;
}
const ContactLaw& DemSystem::kind_wall_law(int a) const {
  return per_kind_laws_ ? wall_laws_[a] : wall_law_;
}

double DemSystem::rayleigh_of(double r_min, double rho_max) const {
  double step = rayleigh_time_step(r_min, rho_max, settings_.pebble_material);
  if (per_kind_laws_)
    for (const Material& m : settings_.kind_materials)
      step = std::min(step, rayleigh_time_step(r_min, rho_max, m));
  return step;
}

void DemSystem::add(const ParticleSet& more) {
  const std::size_t before = particles_.size();
  for (std::size_t k = 0; k < more.size(); ++k) {
    const std::size_t i =
        particles_.add(more.id[k], more.position[k], more.radius[k], more.density[k],
                       more.velocity[k], more.kind.size() == more.size() ? more.kind[k] : 0);
    if (particles_.kind[i] >= kinds_)
      throw std::invalid_argument("DemSystem::add: a pebble's kind is not a kind");
    particles_.angular_velocity[i] = more.angular_velocity[k];
    particles_.external_force[i] = more.external_force[k];
  }
  if (friction_tabled()) temperature_.resize(particles_.size(), settings_.temperature);
  wall_feature_.resize(particles_.size() * max_wall_contacts, -1);
  wall_history_.resize(particles_.size() * max_wall_contacts, Vec3{});
  if (!drag_coefficient_.empty()) {  // no drag on the new pebbles until the next set_drag
    drag_coefficient_.resize(particles_.size(), 0.0);
    drag_velocity_.resize(particles_.size(), Vec3{});
    derive_drag();
  }
  configure();
  if (!forces_valid_ || before == 0) {
    forces_valid_ = false;
    return;
  }
  // Re-evaluating every contact now would add v_t dt to the histories a second time in this
  // step: only the new pebbles get forces, gravity and their external force (they are inserted
  // where they touch nothing; a contact they do have starts with the next step). The list is
  // rebuilt at the next step's check (it no longer matches the pebble count).
  for (std::size_t i = before; i < particles_.size(); ++i) {
    particles_.force[i] = settings_.gravity * particles_.mass[i] + particles_.external_force[i];
    particles_.torque[i] = Vec3{};
  }
  alike_ = all_alike();
  displacement_bound_ = std::numeric_limits<double>::infinity();
}

void DemSystem::set_drag(std::vector<double> coefficient, std::vector<Vec3> velocity) {
  if (coefficient.size() != particles_.size() || velocity.size() != particles_.size())
    throw std::logic_error("DemSystem::set_drag: one coefficient and velocity per pebble");
  for (const double k : coefficient)
    if (!(k >= 0.0)) throw std::logic_error("DemSystem::set_drag: K must be >= 0");
  drag_coefficient_ = std::move(coefficient);
  drag_velocity_ = std::move(velocity);
  derive_drag();
}

void DemSystem::derive_drag() {
  const std::size_t n = drag_coefficient_.size();
  drag_push_.resize(n);
  drag_shrink_.resize(n);
  const double half = 0.5 * settings_.time_step;
  for (std::size_t i = 0; i < n; ++i) {
    const double kd = drag_coefficient_[i];
    // The kicked velocity with the drag K (U - v) at it: v <- (v + cv (F + K U)) / (1 + cv K),
    // cv = dt / (2 m); K = 0 gives v + cv F, bit for bit (F is never -0: it starts at m g).
    drag_push_[i] = drag_velocity_[i] * kd;
    drag_shrink_[i] = 1.0 / (1.0 + half * particles_.inv_mass[i] * kd);
  }
}

void DemSystem::set_temperatures(const std::vector<double>& temperature) {
  if (temperature.size() != particles_.size())
    throw std::logic_error("DemSystem::set_temperatures: one temperature per pebble");
  for (const double t : temperature)
    if (!(std::isfinite(t) && t > 0.0))
      throw std::logic_error("DemSystem::set_temperatures: T must be finite and > 0 K");
  if (friction_tabled()) temperature_ = temperature;
}

double DemSystem::pebble_friction(double temperature) const {
  return pebble_friction_.empty() ? pebble_law_.friction : pebble_friction_(temperature);
}
double DemSystem::wall_friction(double temperature) const {
  return wall_friction_.empty() ? wall_law_.friction : wall_friction_(temperature);
}

void DemSystem::set_external_forces(const std::vector<Vec3>& external) {
  auto& P = particles_;
  if (external.size() != P.size())
    throw std::logic_error("DemSystem::set_external_forces: one force per pebble");
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (forces_valid_) P.force[i] += external[i] - P.external_force[i];
    P.external_force[i] = external[i];
  }
}

void DemSystem::configure() {
  if (particles_.size() == 0) return;
  const double r_min = *std::min_element(particles_.radius.begin(), particles_.radius.end());
  const double rho_max = *std::max_element(particles_.density.begin(), particles_.density.end());
  if (!(r_min > 0.0)) fail("pebble radius must be > 0 (got {} m)", r_min);
  rayleigh_step_ = rayleigh_of(r_min, rho_max);
  DemSettings& s = settings_;
  if (s.time_step <= 0.0) s.time_step = default_time_step_fraction * rayleigh_step_;
  const double limit = max_time_step_fraction * rayleigh_step_;
  if (s.time_step > limit * (1.0 + 1e-12))
    throw DemError(
        DemError::Cause::time_step_above_limit,
        fmt::format("time step {:.4g} s is above the stability limit {:.4g} s (0.3 x the "
                    "Rayleigh step {:.4g} s of the smallest pebble)",
                    s.time_step, limit, rayleigh_step_),
        s.time_step, rayleigh_step_, s.time_step, limit);
  if (s.added_mass_density > 0.0)  // the kicks' inverse mass: 1 / (m + C_a rho_f V_p)
    for (std::size_t i = 0; i < particles_.size(); ++i)
      particles_.inv_mass[i] =
          1.0 / (particles_.mass[i] + s.added_mass_density * sphere_volume(particles_.radius[i]));
  if (s.skin <= 0.0) s.skin = 0.2 * r_min;
  if (list_.skin() != s.skin)
    list_ = NeighborList(s.skin, box_min_of(cavity_, 0.1), box_max_of(cavity_, 0.1));
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const Vec3& p = particles_.position[i];
    const bool finite = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    if (!finite || !cavity_.contains(p, 0.0)) {
      fail(
          "pebble id {} at ({:.4f}, {:.4f}, {:.4f}) m lies outside the cavity (wall radius there "
          "{:.4f} m, z range [{:.4f}, {:.4f}] m); move it inside",
          particles_.id[i], p.x, p.y, p.z, cavity_.radius_at(p.z), cavity_.z_bottom(),
          cavity_.z_top());
    }
  }
}

bool DemSystem::all_alike() const {
  const auto& P = particles_;
  for (std::size_t i = 1; i < P.size(); ++i)
    if (P.radius[i] != P.radius[0] || P.mass[i] != P.mass[0]) return false;
  return P.size() > 0;
}

bool DemSystem::update_neighbors(int moved) {
  bool due = moved != 0;
  if (moved < 0) {
    const double d2 = list_.max_displacement2(particles_.position);
    due = list_.rebuild_due(d2);
    if (!due) displacement_bound_ = std::sqrt(d2);
  }
  if (!rebuild_every_step_ && !due) return false;
  displacement_bound_ = 0.0;
  // Every rebuild: all pebbles finite and inside (a leak or a blow-up is an error, not a result).
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const Vec3& p = particles_.position[i];
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)))
      throw DemError(DemError::Cause::unstable,
                     fmt::format("pebble id {} has a non-finite position at t = {:.6g} s (step "
                                 "{}): the simulation became unstable",
                                 particles_.id[i], time_, steps_),
                     settings_.time_step, rayleigh_step_);
    const double r = std::sqrt(p.x * p.x + p.y * p.y);
    if (r > cavity_.radius_at(p.z) || p.z < cavity_.z_bottom() || p.z > cavity_.z_top())
      throw DemError(DemError::Cause::left_cavity,
                     fmt::format("pebble id {} left the cavity at ({:.4f}, {:.4f}, {:.4f}) m, t = "
                                 "{:.6g} s: overlaps grew too large",
                                 particles_.id[i], p.x, p.y, p.z, time_),
                     settings_.time_step, rayleigh_step_);
  }
  // Also at the first build after pebbles were added: they come at the end of the arrays, so
  // until a sort their partners lie a whole bed of indices away (the list gap, hence the threads'
  // deferred zones, spans the bed). The rule reads only the list and the pebbles (a checkpoint
  // holds both), so a restart sorts at the same builds.
  const bool count_changed = list_.pebble_count() != particles_.size();
  const bool sort = settings_.sort_interval > 0 &&
                    (list_.builds() % settings_.sort_interval == 0 || count_changed);
  if (sort && !rebuild_every_step_) {
    const double r_max = *std::max_element(particles_.radius.begin(), particles_.radius.end());
    std::vector<std::size_t> order =
        list_.cell_order(particles_.position, 2.0 * r_max + settings_.skin);
    particles_.permute(order);
    std::vector<int> wf(wall_feature_.size());
    std::vector<Vec3> wh(wall_history_.size());
    for (std::size_t k = 0; k < order.size(); ++k)
      for (int s = 0; s < max_wall_contacts; ++s) {
        wf[k * max_wall_contacts + s] = wall_feature_[order[k] * max_wall_contacts + s];
        wh[k * max_wall_contacts + s] = wall_history_[order[k] * max_wall_contacts + s];
      }
    wall_feature_.swap(wf);
    wall_history_.swap(wh);
    if (!drag_coefficient_.empty()) {
      std::vector<double> k(order.size());
      std::vector<Vec3> u(order.size());
      for (std::size_t q = 0; q < order.size(); ++q)
        k[q] = drag_coefficient_[order[q]], u[q] = drag_velocity_[order[q]];
      drag_coefficient_.swap(k);
      drag_velocity_.swap(u);
      derive_drag();
    }
    if (!temperature_.empty()) {
      std::vector<double> t(order.size());
      for (std::size_t q = 0; q < order.size(); ++q) t[q] = temperature_[order[q]];
      temperature_.swap(t);
    }
    list_.build_permuted(particles_.position, particles_.radius, order);
  } else {
    list_.build(particles_.position, particles_.radius);
  }
  find_wall_candidates();
  return true;
}

void DemSystem::find_wall_candidates() {
  // Until the next rebuild no pebble moves more than skin / 2, so only pebbles within radius +
  // skin of a wall now can touch one before then; the others skip the wall search.
  const std::size_t n = particles_.size();
  std::vector<std::uint8_t> near(n, 0);
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i)
    cavity_.for_each_contact(particles_.position[i], particles_.radius[i] + settings_.skin,
                             [&](const geometry::WallContact&) { near[i] = 1; });
  wall_candidates_.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (near[i]) wall_candidates_.push_back(static_cast<std::uint32_t>(i));
}

std::pair<const std::uint32_t*, const std::uint32_t*> DemSystem::wall_candidates(
    std::size_t i0, std::size_t i1) const {
  const std::uint32_t *begin = wall_candidates_.data(), *end = begin + wall_candidates_.size();
  const std::uint32_t* first = std::lower_bound(begin, end, i0);
  return {first, std::lower_bound(first, end, i1)};
}

SimdTarget DemSystem::simd_target() const {
  // The vector kernel has the spring-only Coulomb cap and constant friction: the total cap and a
  // friction table run the scalar loop; so do kinds of different contact laws (the vector
  // kernel holds one law).
  if (pebble_law_.cap_total || wall_law_.cap_total || friction_tabled() || per_kind_laws_)
    return SimdTarget::scalar;
  return resolve_simd_target(settings_.simd);
}

bool DemSystem::uses_vector_kernel() const {
  return simd_target() != SimdTarget::scalar;
}

}  // namespace pebsim::dem
