#include "dem/dem_system.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/binary_io.hpp"
#include "core/error.hpp"

namespace pebsim::dem {

double rayleigh_time_step(double radius, double density, const Material& m) {
  const double shear_modulus = m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio));
  return pi * radius * std::sqrt(density / shear_modulus) / (0.1631 * m.poisson_ratio + 0.8766);
}

namespace {
// Rotates a contact's tangential history into the current tangent plane, keeping its length
// (the contact frame turns with the pebbles). Skipped when the normal part is negligible.
inline void keep_in_tangent_plane(Vec3& h, const Vec3& n) {
  const double hn = dot(h, n);
  const double h2 = norm2(h);
  if (hn * hn <= 1e-16 * h2) return;
  h -= n * hn;
  const double h2new = h2 - hn * hn;
  if (h2new > 0.0) h *= std::sqrt(h2 / h2new);
}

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
      list_(settings.skin, box_min_of(cavity_, 0.1), box_max_of(cavity_, 0.1)) {
  wall_feature_.assign(particles_.size() * max_wall_contacts, -1);
  wall_history_.assign(particles_.size() * max_wall_contacts, Vec3{});
  configure();
}

void DemSystem::add(const ParticleSet& more) {
  for (std::size_t k = 0; k < more.size(); ++k) {
    const std::size_t i = particles_.add(more.id[k], more.position[k], more.radius[k],
                                         more.density[k], more.velocity[k]);
    particles_.angular_velocity[i] = more.angular_velocity[k];
    particles_.external_force[i] = more.external_force[k];
  }
  wall_feature_.resize(particles_.size() * max_wall_contacts, -1);
  wall_history_.resize(particles_.size() * max_wall_contacts, Vec3{});
  configure();
  forces_valid_ = false;
}

void DemSystem::configure() {
  if (particles_.size() == 0) return;
  const double r_min = *std::min_element(particles_.radius.begin(), particles_.radius.end());
  const double rho_max = *std::max_element(particles_.density.begin(), particles_.density.end());
  if (!(r_min > 0.0)) fail("pebble radius must be > 0 (got {} m)", r_min);
  rayleigh_step_ = rayleigh_time_step(r_min, rho_max, settings_.pebble_material);
  DemSettings& s = settings_;
  if (s.time_step <= 0.0) s.time_step = default_time_step_fraction * rayleigh_step_;
  if (s.time_step > max_time_step_fraction * rayleigh_step_ * (1.0 + 1e-12))
    fail(
        "time step {:.4g} s is above the stability limit {:.4g} s (0.3 x the Rayleigh step {:.4g} "
        "s "
        "of the smallest pebble); use dem.time_step <= {:.4g} or leave it out for the default "
        "0.15 x Rayleigh",
        s.time_step, max_time_step_fraction * rayleigh_step_, rayleigh_step_,
        max_time_step_fraction * rayleigh_step_);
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
    due = !(d2 <= list_.rebuild_distance2());
    if (!due) displacement_bound_ = std::sqrt(d2);
  }
  if (!rebuild_every_step_ && !due) return false;
  displacement_bound_ = 0.0;
  // Every rebuild: all pebbles finite and inside (a leak or a blow-up is an error, not a result).
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const Vec3& p = particles_.position[i];
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)))
      fail(
          "pebble id {} has a non-finite position at t = {:.6g} s (step {}): the simulation became "
          "unstable; reduce dem.time_step (now {:.4g} s, Rayleigh step {:.4g} s)",
          particles_.id[i], time_, steps_, settings_.time_step, rayleigh_step_);
    const double r = std::sqrt(p.x * p.x + p.y * p.y);
    if (r > cavity_.radius_at(p.z) || p.z < cavity_.z_bottom() || p.z > cavity_.z_top())
      fail(
          "pebble id {} left the cavity at ({:.4f}, {:.4f}, {:.4f}) m, t = {:.6g} s: overlaps grew "
          "too large; reduce dem.time_step or the insertion speed",
          particles_.id[i], p.x, p.y, p.z, time_);
  }
  const bool sort = settings_.sort_interval > 0 && list_.builds() % settings_.sort_interval == 0;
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
  near_wall_.assign(n, 0);
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t near = 0;
    cavity_.for_each_contact(particles_.position[i], particles_.radius[i] + settings_.skin,
                             [&](const geometry::WallContact&) { near = 1; });
    near_wall_[i] = near;
  }
}

bool DemSystem::uses_vector_kernel() const {
  return settings_.pair_kernel == PairKernel::automatic && vector_pair_kernel_available();
}

void DemSystem::find_wall_hits(std::size_t i, WallBlock& hits) {
  // Each touched wall feature keeps its tangential history in one of the pebble's slots.
  int* slot_feature = wall_feature_.data() + i * max_wall_contacts;
  Vec3* slot_hist = wall_history_.data() + i * max_wall_contacts;
  bool touched[max_wall_contacts] = {false, false, false, false};
  // Alike pebbles: element 0's radius (the radius array is not streamed otherwise).
  const double radius = particles_.radius[alike_ ? 0 : i];
  cavity_.for_each_contact(particles_.position[i], radius, [&](const geometry::WallContact& c) {
    int s = -1;
    for (int q = 0; q < max_wall_contacts; ++q)
      if (slot_feature[q] == c.feature) s = q;
    if (s < 0)
      for (int q = 0; q < max_wall_contacts && s < 0; ++q)
        if (slot_feature[q] < 0) s = q, slot_feature[q] = c.feature, slot_hist[q] = Vec3{};
    if (s >= 0) touched[s] = true;
    const auto slot = s >= 0 ? static_cast<std::int32_t>(i * max_wall_contacts + s) : -1;
    hits.add(static_cast<std::uint32_t>(i), slot, c.overlap, c.normal);
  });
  for (int q = 0; q < max_wall_contacts; ++q)
    if (!touched[q]) slot_feature[q] = -1;
}

void DemSystem::evaluate_wall_hits(WallBlock& hits) const {
  // Same law as the pairs, with R* = R_i, m* = m_i.
  hits.size_results();
  for (std::size_t q = 0; q < hits.size(); ++q) {
    const std::size_t i = hits.pebble[q];
    const Vec3 vi = particles_.velocity[i], wi = particles_.angular_velocity[i];
    const std::size_t e = alike_ ? 0 : i;  // alike pebbles: element 0
    const double ri = particles_.radius[e], mi = particles_.mass[e];
    const Vec3 nrm{hits.nx[q], hits.ny[q], hits.nz[q]};
    const double overlap = hits.overlap[q];
    const double ai = ri - overlap;
    const Vec3 vrel = vi - cross(wi * ai, nrm);
    const double vn = dot(vrel, nrm);
    const Vec3 vt = vrel - nrm * vn;
    // A contact without a slot (a fifth simultaneous one) starts its spring afresh.
    Vec3 h = hits.slot[q] >= 0 ? wall_history_[hits.slot[q]] : Vec3{};
    keep_in_tangent_plane(h, nrm);
    Vec3 ft;
    const double fn = wall_law_.evaluate(ri, mi, overlap, vn, vt, settings_.time_step, h, ft);
    const Vec3 force = nrm * fn + ft;
    const Vec3 torque = cross(nrm, ft) * ai;  // the torque on the pebble is minus this
    hits.fx[q] = force.x, hits.fy[q] = force.y, hits.fz[q] = force.z;
    hits.tx[q] = torque.x, hits.ty[q] = torque.y, hits.tz[q] = torque.z;
    hits.hx[q] = h.x, hits.hy[q] = h.y, hits.hz[q] = h.z;
  }
}

void DemSystem::add_wall_hits(const WallBlock& hits, Vec3* f, Vec3* t, Vec3& wall_sum) {
  for (std::size_t q = 0; q < hits.size(); ++q) {
    const std::uint32_t i = hits.pebble[q];
    const Vec3 force{hits.fx[q], hits.fy[q], hits.fz[q]};
    f[i] += force;
    wall_sum += force;
    t[i] -= Vec3{hits.tx[q], hits.ty[q], hits.tz[q]};
    if (hits.slot[q] >= 0) wall_history_[hits.slot[q]] = Vec3{hits.hx[q], hits.hy[q], hits.hz[q]};
  }
}

namespace {
// The contiguous block of [0, n) that thread `tid` of `threads` owns: the partition of OpenMP's
// schedule(static) in libgomp, so the kick loops keep the same pebbles on the same thread.
std::pair<std::size_t, std::size_t> static_block(std::size_t n, int threads, int tid) {
  const std::size_t t = static_cast<std::size_t>(threads), id = static_cast<std::size_t>(tid);
  std::size_t q = n / t, r = n % t;
  if (id < r) ++q, r = 0;
  const std::size_t begin = q * id + r;
  return {begin, begin + q};
}
}  // namespace

void DemSystem::compute_forces(int moved, bool initialised) {
  sweep<0, false>(moved, initialised);
}

void DemSystem::find_foreign_ends(int threads) {
  const std::size_t n = particles_.size();
  const std::uint32_t* off = list_.offsets().data();
  const std::uint32_t* nbr = list_.partners().data();
  const std::size_t gap = list_.max_partner_gap();
  foreign_end_.assign(threads, 0);
  for (int q = 0; q < threads; ++q) {
    const auto [first, last] = static_block(n, threads, q);
    std::size_t end = last;
    // Partners are sorted and j - i <= gap: only the last `gap` pebbles can reach past `last`.
    for (std::size_t i = last - first > gap ? last - gap : first; i < last; ++i)
      if (off[i + 1] > off[i]) end = std::max<std::size_t>(end, nbr[off[i + 1] - 1] + 1);
    foreign_end_[q] = end;
  }
  foreign_key_ = {list_.builds(), threads, static_cast<std::int64_t>(n)};
}

template <int half_kicks, bool drift>
double DemSystem::sweep(int moved, bool initialised) {
  if (update_neighbors(moved) || !forces_valid_) alike_ = all_alike();
  const std::size_t n = particles_.size();
  const int threads = n >= parallel_threshold ? omp_get_max_threads() : 1;
  if (foreign_key_ !=
      std::array<std::int64_t, 3>{list_.builds(), threads, static_cast<std::int64_t>(n)})
    find_foreign_ends(threads);
  // Each thread adds straight into its own pebbles' force and torque; a pair's contribution to a
  // later thread's pebble goes to the thread's buffer, which stays zero between steps (the
  // reduction clears what it consumed).
  if (force_buffer_.size() != n * (threads - 1)) {
    force_buffer_.assign(n * (threads - 1), Vec3{});
    torque_buffer_.assign(n * (threads - 1), Vec3{});
  }
  wall_force_buffer_.assign(threads, Vec3{});
  const bool vector_kernel = uses_vector_kernel();
  if (vector_kernel && pair_blocks_.size() != static_cast<std::size_t>(threads))
    pair_blocks_.resize(threads);
  if (wall_blocks_.size() != static_cast<std::size_t>(threads)) wall_blocks_.resize(threads);
  const double dt = settings_.time_step;
  const Vec3* x = particles_.position.data();
  const Vec3* v = particles_.velocity.data();
  const Vec3* w = particles_.angular_velocity.data();
  const double* rad = particles_.radius.data();
  const double* mass = particles_.mass.data();
  const std::uint32_t* off = list_.offsets().data();
  const std::uint32_t* nbr = list_.partners().data();
  Vec3* hist = list_.history().data();
  const ContactLaw pl = pebble_law_;
  PairInput input;
  input.position = x, input.velocity = v, input.angular_velocity = w;
  input.radius = rad, input.mass = mass, input.pebbles = n;
  input.offsets = off, input.partner = nbr, input.pairs = list_.pair_count();
  input.history = hist, input.law = &pl, input.dt = dt;
  input.force = particles_.force.data(), input.torque = particles_.torque.data();
  if (alike_) {
    // The pair formulas below with ri = rj and mi = mj, so the numbers are the same.
    const double r = rad[0], m = mass[0], rsum = r + r, msum = m + m;
    const double inv = 1.0 / (rsum * msum);
    input.uniform = true;
    input.uniform_radius = r;
    input.uniform_effective_radius = r * r * msum * inv;
    input.uniform_effective_mass = m * m * rsum * inv;
  }
  const ContactLaw wl = wall_law_;
  const WallInput wall_input{v,
                             w,
                             rad,
                             mass,
                             wall_history_.data(),
                             &wl,
                             dt,
                             alike_,
                             alike_ ? rad[0] : 0.0,
                             alike_ ? mass[0] : 0.0};
  bool too_many_partners = false;
  double vmax2 = 0.0;
  const std::size_t prefetch_gap = list_.max_partner_gap() + 64;

#pragma omp parallel num_threads(threads) reduction(|| : too_many_partners) reduction(max : vmax2)
  {
    const int tid = omp_get_thread_num();
    // Every pass of a step uses the same static partition (contiguous blocks), so each thread
    // keeps the same pebbles (and their cache lines) from forces to kick to forces.
    const auto [first, last] = static_block(n, threads, tid);
    Vec3* f = particles_.force.data();
    Vec3* t = particles_.torque.data();
    Vec3* fb = tid + 1 < threads ? force_buffer_.data() + tid * n : nullptr;
    Vec3* tb = tid + 1 < threads ? torque_buffer_.data() + tid * n : nullptr;
    // This thread's first pebbles up to `deferred_end` are partners of earlier threads' pebbles:
    // they are complete, and may move, only once those threads are done.
    // At least eight: the kernel loads the owners' data eight pebbles at a time, and the unused
    // lanes of the previous thread's last load must not see pebbles that move meanwhile.
    std::size_t deferred_end = tid > 0 ? first + 8 : first;
    for (int q = 0; q < tid; ++q) deferred_end = std::max(deferred_end, foreign_end_[q]);
    deferred_end = std::min(deferred_end, last);
    Vec3 wall_sum{};
    WallBlock& hits = wall_blocks_[tid];
    // The wall contacts of pebbles [i0, i1): found, evaluated back to back (independent contacts
    // in a row overlap their square-root chains), then added.
    auto add_walls = [&](std::size_t i0, std::size_t i1, bool vector) {
      hits.clear();
      for (std::size_t i = i0; i < i1; ++i)
        if (near_wall_[i]) find_wall_hits(i, hits);
      if (hits.size() == 0) return;
      if (vector)
        evaluate_wall_block(wall_input, hits);
      else
        evaluate_wall_hits(hits);
      add_wall_hits(hits, f, t, wall_sum);
    };
    // Pebbles [i0, i1) after their pairs and walls: no later contribution of this step reaches
    // them (a pair (i, j) is listed under i < j), so they are kicked (and drifted) now, while their
    // data is in the cache.
    auto kick_done = [&](std::size_t i0, std::size_t i1) {
      if constexpr (half_kicks > 0)
        vmax2 = std::max(vmax2, kick_pebbles<half_kicks, drift>(std::max(i0, deferred_end), i1));
    };
    if (!initialised)  // nobody else adds into this thread's pebbles in place
      for (std::size_t i = first; i < last; ++i) {
        f[i] = settings_.gravity * mass[i] + particles_.external_force[i];
        t[i] = Vec3{};
      }
    // Both paths add the contributions in the same order: per pebble every pair in list order
    // (a pair adds to both its pebbles), then its walls, then what earlier threads added.
    if (vector_kernel) {
      // Blocks of whole pebbles with at most PairBlock::capacity listed pairs: the vector passes
      // evaluate the block's touching pairs, then the results are added pair by pair.
      PairBlock& block = pair_blocks_[tid];
      PairInput block_input = input;  // with this thread's prefetch range
      static_assert(PairBlock::capacity >= max_partners, "a pebble's partners must fit a block");
      for (std::size_t i0 = first; i0 < last;) {
        std::size_t i1 = i0;
        while (i1 < last && off[i1 + 1] - off[i0] <= PairBlock::capacity) {
          if (off[i1 + 1] - off[i1] > max_partners) too_many_partners = true;
          ++i1;
        }
        if (i1 == i0) {  // one pebble with more partners than a block holds: a blown-up bed
          too_many_partners = true;
          ++i0;
          continue;
        }
        // Pebbles become partners j before they become owners i: the kernel fetches their data
        // into the cache one list gap ahead of the owners (the hardware prefetchers do not reach
        // that far), spread over its loop (a burst of misses would stall it).
        block_input.prefetch_first = std::min(n, i0 + prefetch_gap);
        block_input.prefetch_last = std::min(n, i1 + prefetch_gap);
        block_input.prefetch_own_last = last;
        // The wall slots of the next block's pebbles near a wall (a sparse pattern the hardware
        // does not follow).
        for (std::size_t i = i1; i < std::min(last, i1 + (i1 - i0)); ++i)
          if (near_wall_[i]) {
            __builtin_prefetch(wall_feature_.data() + i * max_wall_contacts, 1);
            __builtin_prefetch(wall_history_.data() + i * max_wall_contacts, 1);
            __builtin_prefetch(wall_history_.data() + i * max_wall_contacts + 3, 1);
          }
        evaluate_pair_block(block_input, i0, i1, block);
        accumulate_pairs(block, input.uniform, f, t, last, fb, tb, hist);
        add_walls(i0, i1, true);
        kick_done(i0, i1);
        i0 = i1;
      }
    } else {
      constexpr std::size_t block_pebbles = 64;
      for (std::size_t i0 = first; i0 < last; i0 += block_pebbles) {
        const std::size_t i1 = std::min(last, i0 + block_pebbles);
        for (std::size_t i = i0; i < i1; ++i) {
          const Vec3 xi = x[i], vi = v[i], wi = w[i];
          const double ri = rad[i], mi = mass[i];
          // Pass 1, branch-free: which list partners touch i (about two in three in a dense bed).
          std::uint32_t touching[max_partners];
          std::uint32_t count = 0;
          const std::uint32_t begin = off[i], end = off[i + 1];
          for (std::uint32_t k = begin; k < end && count < max_partners; ++k) {
            const std::uint32_t j = nbr[k];
            const double rsum = ri + rad[j];
            touching[count] = k;
            count += norm2(xi - x[j]) < rsum * rsum ? 1u : 0u;
          }
          if (end - begin > max_partners) too_many_partners = true;  // reported after the loop
          // Pass 2: the contact law on the touching pairs only; others lose their history.
          std::uint32_t next_touching = 0;
          for (std::uint32_t k = begin; k < end; ++k) {
            if (next_touching >= count || touching[next_touching] != k) {
              hist[k] = Vec3{};
              continue;
            }
            ++next_touching;
            const std::uint32_t j = nbr[k];
            const Vec3 d = xi - x[j];
            const double dist2 = norm2(d);
            const double rsum = ri + rad[j];
            const double dist = std::sqrt(dist2);
            const Vec3 nrm = d * (1.0 / dist);  // from j to i
            const double overlap = rsum - dist;
            const double ai = ri - 0.5 * overlap, aj = rad[j] - 0.5 * overlap;
            const Vec3 vrel = vi - v[j] - cross(wi * ai + w[j] * aj, nrm);
            const double vn = dot(vrel, nrm);
            const Vec3 vt = vrel - nrm * vn;
            Vec3& h = hist[k];
            keep_in_tangent_plane(h, nrm);
            // R* = ri rj / (ri + rj), m* = mi mj / (mi + mj), with one division.
            const double msum = mi + mass[j];
            const double inv = 1.0 / (rsum * msum);
            const double reff = ri * rad[j] * msum * inv;
            const double meff = mi * mass[j] * rsum * inv;
            Vec3 ft;
            const double fn = pl.evaluate(reff, meff, overlap, vn, vt, dt, h, ft);
            const Vec3 fpair = nrm * fn + ft;
            const Vec3 tq = cross(nrm, ft);  // torque on i is -ai n x F_t, on j -aj n x F_t
            f[i] += fpair;
            t[i] -= tq * ai;
            Vec3* fj = j < last ? f : fb;  // a later thread's pebble: into the buffer
            Vec3* tj = j < last ? t : tb;
            fj[j] -= fpair;
            tj[j] -= tq * aj;
          }
        }
        add_walls(i0, i1, false);
        kick_done(i0, i1);
      }
    }
    wall_force_buffer_[tid] = wall_sum;
    if (threads > 1) {
      // The deferred pebbles: add what earlier threads contributed, in thread order
      // (deterministic for a fixed thread count), and clear their buffers; then kick them.
#pragma omp barrier
      for (std::size_t i = first; i < deferred_end; ++i)
        for (int q = 0; q < tid; ++q)
          if (i < foreign_end_[q]) {
            f[i] += force_buffer_[q * n + i];
            t[i] += torque_buffer_[q * n + i];
            force_buffer_[q * n + i] = Vec3{};
            torque_buffer_[q * n + i] = Vec3{};
          }
      if constexpr (half_kicks > 0)
        vmax2 = std::max(vmax2, kick_pebbles<half_kicks, drift>(first, deferred_end));
    }
  }
  if (too_many_partners)
    fail(
        "a pebble has more than {} neighbours at t = {:.6g} s: overlaps became unphysical; reduce "
        "dem.time_step (now {:.4g} s)",
        max_partners, time_, settings_.time_step);
  wall_force_ = Vec3{};
  for (const Vec3& w : wall_force_buffer_) wall_force_ += w;
  forces_valid_ = true;
  return vmax2;
}

template <int half_kicks, bool drift>
double DemSystem::kick_pebbles(std::size_t first, std::size_t last) {
  const double dt = settings_.time_step, half = 0.5 * dt;
  auto& P = particles_;
  const Vec3 g = settings_.gravity;
  // Alike pebbles: one mass and inertia for all (element 0), so the pass streams less memory.
  const std::size_t each = alike_ ? 0 : 1;
  const double *mass = P.mass.data(), *inv_mass = P.inv_mass.data();
  const double* inv_inertia = P.inv_inertia.data();
  const bool external = has_external_;
  double vmax2 = 0.0;
  int bad = 0;
  for (std::size_t i = first; i < last; ++i) {
    const Vec3 f = P.force[i], t = P.torque[i];
    const double cv = half * inv_mass[i * each], cw = half * inv_inertia[i * each];
    Vec3 v = P.velocity[i], w = P.angular_velocity[i];
    for (int k = 0; k < half_kicks; ++k) {
      v += f * cv;
      w += t * cw;
    }
    P.velocity[i] = v;
    P.angular_velocity[i] = w;
    if constexpr (drift) {
      P.position[i] += v * dt;
      const double v2 = norm2(v);
      vmax2 = std::max(vmax2, v2);
      bad |= std::isnan(v2) ? 1 : 0;  // std::max drops NaN
      const Vec3 weight = g * mass[i * each];
      P.force[i] = external ? weight + P.external_force[i] : weight;
      P.torque[i] = Vec3{};
    }
  }
  return bad ? std::numeric_limits<double>::infinity() : vmax2;
}

template <int half_kicks, bool drift>
double DemSystem::kick() {
  const std::size_t n = particles_.size();
  const int threads = n >= parallel_threshold ? omp_get_max_threads() : 1;
  double vmax2 = 0.0;
#pragma omp parallel num_threads(threads) reduction(max : vmax2)
  {
    const auto [first, last] = static_block(n, threads, omp_get_thread_num());
    vmax2 = std::max(vmax2, kick_pebbles<half_kicks, drift>(first, last));
  }
  return vmax2;
}

int DemSystem::advance_displacement_bound(double vmax2) {
  // This step's drift moved no pebble farther than sqrt(vmax2) dt. Only when the sum of these
  // since the last check nears skin/2 are the displacements themselves checked (update_neighbors),
  // so the list is rebuilt at the same steps as by checking every step (the 1 % margin covers
  // rounding), without streaming the reference positions every step.
  displacement_bound_ += std::sqrt(vmax2) * settings_.time_step;
  return displacement_bound_ < 0.99 * std::sqrt(list_.rebuild_distance2()) ? 0 : -1;
}

void DemSystem::run(std::int64_t n) {
  if (n <= 0) return;
  if (!forces_valid_) compute_forces();
  // Velocity Verlet: half kick, drift, forces, half kick. The closing half kick of one step and
  // the opening half kick and drift of the next are one kick (the same operations in the same
  // order as two), made per block of pebbles inside the force sweep, as soon as the block's forces
  // are complete.
  // External forces are set between calls (the coupling's fluid force): skip them when all zero.
  has_external_ = std::any_of(particles_.external_force.begin(), particles_.external_force.end(),
                              [](const Vec3& e) { return e != Vec3{}; });
  int moved = advance_displacement_bound(kick<1, true>());
  for (std::int64_t k = 0; k < n; ++k) {
    if (k + 1 < n)
      moved = advance_displacement_bound(sweep<2, true>(moved, true));
    else
      sweep<1, false>(moved, true);
    time_ += settings_.time_step;
    ++steps_;
  }
}

namespace {
constexpr std::uint64_t state_magic = 0x31454d4442455050ULL;  // "PPEBDEM1"
}

void DemSystem::write_state(std::ostream& os) const {
  const auto& P = particles_;
  binary::write(os, state_magic);
  binary::write(os, settings_.time_step);
  binary::write(os, time_);
  binary::write(os, steps_);
  binary::write(os, static_cast<std::uint8_t>(forces_valid_));
  binary::write(os, P.id);
  binary::write(os, P.position);
  binary::write(os, P.velocity);
  binary::write(os, P.angular_velocity);
  binary::write(os, P.force);
  binary::write(os, P.torque);
  binary::write(os, P.external_force);
  binary::write(os, P.radius);
  binary::write(os, P.density);
  binary::write(os, wall_feature_);
  binary::write(os, wall_history_);
  binary::write(os, wall_force_);
  list_.write_state(os);
}

namespace {
bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
}  // namespace

void DemSystem::read_state(std::istream& is) {
  // Read everything into locals and check it before this system changes: a failure leaves the
  // system as it was, and nothing unchecked ever reaches the force loop.
  std::uint64_t magic = 0;
  binary::read(is, magic);
  if (magic != state_magic)
    fail("checkpoint is corrupt: not a pebsim DEM state (bad magic number)");
  double dt = 0.0, time = 0.0;
  std::int64_t steps = 0;
  std::uint8_t valid = 0;
  binary::read(is, dt);
  binary::read(is, time);
  binary::read(is, steps);
  binary::read(is, valid);
  if (!(std::isfinite(dt) && dt > 0.0))
    fail("checkpoint is corrupt: time step {} s is not a positive number", dt);
  if (steps < 0) fail("checkpoint is corrupt: step count {} is negative", steps);
  if (!(std::isfinite(time) && time >= 0.0))
    fail("checkpoint is corrupt: simulated time {} s is not a finite time >= 0", time);
  // The clock is the sum of `steps` time steps: rounding leaves < steps * 1.1e-16 relative
  // (1e-9 at 1e7 steps); a wrong step count or time step is off by far more.
  if (std::abs(time - static_cast<double>(steps) * dt) > 1e-6 * time + 1e-3 * dt)
    fail("checkpoint is corrupt: {} steps of {} s do not make the simulated time {} s", steps, dt,
         time);
  if (valid > 1) fail("checkpoint is corrupt: force flag {} is neither 0 nor 1", valid);
  ParticleSet P;
  binary::read(is, P.id);
  binary::read(is, P.position);
  binary::read(is, P.velocity);
  binary::read(is, P.angular_velocity);
  binary::read(is, P.force);
  binary::read(is, P.torque);
  binary::read(is, P.external_force);
  binary::read(is, P.radius);
  binary::read(is, P.density);
  const std::size_t n = P.id.size();
  if (n >= std::numeric_limits<std::uint32_t>::max())
    fail("checkpoint is corrupt: {} pebbles (more than a neighbour list can index)", n);
  for (auto* v :
       {&P.position, &P.velocity, &P.angular_velocity, &P.force, &P.torque, &P.external_force})
    if (v->size() != n)
      fail("checkpoint is corrupt: a pebble array has {} entries, the ids {}", v->size(), n);
  if (P.radius.size() != n || P.density.size() != n)
    fail("checkpoint is corrupt: {} radii and {} densities for {} pebbles", P.radius.size(),
         P.density.size(), n);
  {
    std::vector<std::int64_t> ids = P.id;
    std::sort(ids.begin(), ids.end());
    if (n && ids.front() < 0) fail("checkpoint is corrupt: pebble id {} is negative", ids.front());
    if (std::adjacent_find(ids.begin(), ids.end()) != ids.end())
      fail("checkpoint is corrupt: pebble id {} appears twice",
           *std::adjacent_find(ids.begin(), ids.end()));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!(std::isfinite(P.radius[i]) && P.radius[i] > 0.0 && std::isfinite(P.density[i]) &&
          P.density[i] > 0.0))
      fail("checkpoint is corrupt: pebble id {} has radius {} m and density {} kg/m^3", P.id[i],
           P.radius[i], P.density[i]);
    if (!(finite(P.velocity[i]) && finite(P.angular_velocity[i]) && finite(P.force[i]) &&
          finite(P.torque[i]) && finite(P.external_force[i])))
      fail("checkpoint is corrupt: pebble id {} has a non-finite velocity or force", P.id[i]);
    // Centres stay inside (every list build checks it, and a pebble cannot pass a wall).
    if (!cavity_.contains(P.position[i], 0.0))
      fail("checkpoint is corrupt: pebble id {} at ({}, {}, {}) m is outside the cavity", P.id[i],
           P.position[i].x, P.position[i].y, P.position[i].z);
  }
  std::vector<int> wall_feature;
  std::vector<Vec3> wall_history;
  Vec3 wall_force;
  binary::read(is, wall_feature);
  binary::read(is, wall_history);
  binary::read(is, wall_force);
  if (wall_feature.size() != n * max_wall_contacts || wall_history.size() != n * max_wall_contacts)
    fail("checkpoint is corrupt: {} wall-contact slots and {} histories for {} pebbles",
         wall_feature.size(), wall_history.size(), n);
  for (const int f : wall_feature)
    if (f < -1 || f >= cavity_.feature_count())
      fail("checkpoint is corrupt: wall feature {} (the cavity has {})", f,
           cavity_.feature_count());
  for (const Vec3& h : wall_history)
    if (!finite(h)) fail("checkpoint is corrupt: a wall-contact history is not finite");
  if (!finite(wall_force)) fail("checkpoint is corrupt: the wall force is not finite");
  // The list: checked against the pebble count before anything is replaced.
  NeighborList list = list_;
  list.read_state(is, n);
  if (settings_.skin > 0.0 && list.skin() != settings_.skin)
    fail(
        "checkpoint neighbour skin {} m differs from the case's dem.skin = {} m; restart with "
        "the case the checkpoint was written with",
        list.skin(), settings_.skin);
  if (n > 0 && !(list.skin() > 0.0)) fail("checkpoint is corrupt: neighbour skin 0 m");
  // The time step is the case's and never replaced by the checkpoint's (0: derived, as in
  // configure(), from the smallest radius and the largest density).
  double case_dt = settings_.time_step;
  if (case_dt <= 0.0 && n > 0)
    case_dt = default_time_step_fraction *
              rayleigh_time_step(*std::min_element(P.radius.begin(), P.radius.end()),
                                 *std::max_element(P.density.begin(), P.density.end()),
                                 settings_.pebble_material);
  if (dt != case_dt)
    fail(
        "checkpoint time step {} s differs from the case's dem.time_step = {} s; restart with "
        "the case the checkpoint was written with",
        dt, case_dt);

  P.mass.resize(n), P.inv_mass.resize(n), P.inv_inertia.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    P.mass[i] = P.density[i] * sphere_volume(P.radius[i]);
    P.inv_mass[i] = 1.0 / P.mass[i];
    P.inv_inertia[i] = 1.0 / (0.4 * P.mass[i] * P.radius[i] * P.radius[i]);
  }
  time_ = time;
  steps_ = steps;
  particles_ = std::move(P);
  wall_feature_ = std::move(wall_feature);
  wall_history_ = std::move(wall_history);
  wall_force_ = wall_force;
  // The skin the run derived (dem.skin = 0: from its first pebbles) is part of its state.
  if (list.skin() > 0.0) settings_.skin = list.skin();
  configure();  // Rayleigh step (time step and skin are set: only derived, no new choice)
  list_ = std::move(list);
  find_wall_candidates();
  forces_valid_ = valid != 0;
  foreign_key_ = {-1, 0, 0};
  displacement_bound_ =
      std::numeric_limits<double>::infinity();  // a new list, perhaps with the same build count
}

Energy DemSystem::energy() const {
  Energy e;
  const auto& P = particles_;
  for (std::size_t i = 0; i < P.size(); ++i) {
    e.translational += 0.5 * P.mass[i] * norm2(P.velocity[i]);
    e.rotational += 0.5 / P.inv_inertia[i] * norm2(P.angular_velocity[i]);
    e.gravitational -= P.mass[i] * dot(settings_.gravity, P.position[i]);
  }
  const auto& off = list_.offsets();
  const auto& nbr = list_.partners();
  const auto& hist = list_.history();
  for (std::size_t i = 0; i + 1 < off.size() && i < P.size(); ++i)
    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
      const std::uint32_t j = nbr[k];
      const double overlap = P.radius[i] + P.radius[j] - norm(P.position[i] - P.position[j]);
      if (overlap <= 0.0) continue;
      const double reff = P.radius[i] * P.radius[j] / (P.radius[i] + P.radius[j]);
      e.elastic += pebble_law_.normal_energy(reff, overlap);
      e.elastic += 0.5 * pebble_law_.tangential_stiffness_factor * std::sqrt(reff * overlap) *
                   norm2(hist[k]);
    }
  for (std::size_t i = 0; i < P.size(); ++i)
    cavity_.for_each_contact(P.position[i], P.radius[i], [&](const geometry::WallContact& c) {
      e.elastic += wall_law_.normal_energy(P.radius[i], c.overlap);
    });
  return e;
}

ContactStats DemSystem::contact_stats() const {
  ContactStats s;
  const auto& P = particles_;
  s.coordination.assign(P.size(), 0);
  const auto& off = list_.offsets();
  const auto& nbr = list_.partners();
  for (std::size_t i = 0; i + 1 < off.size() && i < P.size(); ++i)
    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
      const std::uint32_t j = nbr[k];
      const double overlap = P.radius[i] + P.radius[j] - norm(P.position[i] - P.position[j]);
      if (overlap <= 0.0) continue;
      ++s.pair_contacts;
      ++s.coordination[i];
      ++s.coordination[j];
      s.max_overlap_over_radius =
          std::max(s.max_overlap_over_radius, overlap / std::min(P.radius[i], P.radius[j]));
    }
  for (std::size_t i = 0; i < P.size(); ++i)
    cavity_.for_each_contact(P.position[i], P.radius[i], [&](const geometry::WallContact& c) {
      ++s.wall_contacts;
      s.max_overlap_over_radius = std::max(s.max_overlap_over_radius, c.overlap / P.radius[i]);
    });
  s.mean_coordination = P.size() ? 2.0 * static_cast<double>(s.pair_contacts) / P.size() : 0.0;
  return s;
}

double DemSystem::memory_bytes_per_pebble() const {
  const auto& P = particles_;
  if (P.size() == 0) return 0.0;
  const double particle_bytes =
      P.id.capacity() * 8.0 +
      (P.position.capacity() + P.velocity.capacity() + P.angular_velocity.capacity() +
       P.force.capacity() + P.torque.capacity() + P.external_force.capacity()) *
          sizeof(Vec3) +
      (P.radius.capacity() + P.density.capacity() + P.mass.capacity() + P.inv_mass.capacity() +
       P.inv_inertia.capacity()) *
          8.0;
  const double other =
      list_.memory_bytes() + wall_feature_.capacity() * sizeof(int) +
      (wall_history_.capacity() + force_buffer_.capacity() + torque_buffer_.capacity()) *
          sizeof(Vec3);
  return (particle_bytes + other) / static_cast<double>(P.size());
}

}  // namespace pebsim::dem
