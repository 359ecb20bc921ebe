/// DemSystem's stepping: the force sweep (pairs and walls, scalar or vector), the kicks and drift
/// of velocity Verlet, and run() (docs/dem.md, "Time integration").
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <tuple>
#include <utility>

#include "core/error.hpp"
#include "core/stop.hpp"
#include "dem/contact.hpp"
#include "dem/dem_error.hpp"
#include "dem/dem_system.hpp"

namespace pebsim::dem {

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
  hits.size_results();
  const auto& P = particles_;
  for (std::size_t q = 0; q < hits.size(); ++q) {
    const std::size_t i = hits.pebble[q];
    const std::size_t e = alike_ ? 0 : i;  // alike pebbles: element 0
    const ContactBody pebble{P.position[i], P.velocity[i], P.angular_velocity[i], P.radius[e],
                             P.mass[e]};
    const WallBody wall{Vec3{hits.nx[q], hits.ny[q], hits.nz[q]}, hits.overlap[q]};
    // A contact without a slot (a fifth simultaneous one) starts its spring afresh.
    const Vec3 h = hits.slot[q] >= 0 ? wall_history_[hits.slot[q]] : Vec3{};
    ContactLaw tabled_law;  // with a friction table: mu at this contact's temperature
    const ContactLaw* law = per_kind_laws_ ? &wall_laws_[P.kind[i]] : &wall_law_;
    if (wall_law_.friction_tabled) {
      tabled_law = *law;
      tabled_law.friction = wall_friction_(wall_contact_temperature(temperature_[i]));
      law = &tabled_law;
    }
    const ContactResult c = wall_contact(*law, pebble, wall, h, settings_.time_step);
    const Vec3 torque = -c.torque_i;  // WallBlock holds minus the torque on the pebble
    hits.fx[q] = c.force.x, hits.fy[q] = c.force.y, hits.fz[q] = c.force.z;
    hits.tx[q] = torque.x, hits.ty[q] = torque.y, hits.tz[q] = torque.z;
    hits.hx[q] = c.history.x, hits.hy[q] = c.history.y, hits.hz[q] = c.history.z;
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

std::pair<std::size_t, std::size_t> DemSystem::thread_block(int threads, int tid) const {
  const std::size_t n = particles_.size();
  if (foreign_key_ ==
      std::array<std::int64_t, 3>{list_.builds(), threads, static_cast<std::int64_t>(n)})
    return {split_[tid], split_[tid + 1]};
  return static_block(n, threads, tid);
}

void DemSystem::compute_forces(int moved, bool initialised) {
  sweep<0, false>(moved, initialised);
}

void DemSystem::find_foreign_ends(int threads) {
  const std::size_t n = particles_.size();
  const std::uint32_t* off = list_.offsets().data();
  const std::uint32_t* nbr = list_.partners().data();
  const std::size_t gap = list_.max_partner_gap();
  // The work estimate is the list's; the shares follow the speeds measured since the last split.
  const std::array<std::int64_t, 2> work_key{list_.builds(), static_cast<std::int64_t>(n)};
  if (pebble_work_key_ != work_key) {
    pebble_work_ = pebble_work(list_, particles_.radius);
    pebble_work_key_ = work_key;
  }
  split_ = work_split(pebble_work_, threads, thread_speeds_.next_shares(threads), &split_work_);
  foreign_end_.assign(threads, 0);
  shared_end_.assign(threads, 0);
  std::size_t reach = 0;  // the farthest partner of the threads before q
  for (int q = 0; q < threads; ++q) {
    const std::size_t first = split_[q], last = split_[q + 1];
    std::size_t end = last;
    // Partners are sorted and j - i <= gap: only the last `gap` pebbles can reach past `last`.
    for (std::size_t i = last - first > gap ? last - gap : first; i < last; ++i)
      if (off[i + 1] > off[i] && nbr[off[i + 1] - 1] >= last)
        end = std::max<std::size_t>(end, nbr[off[i + 1] - 1] + 1);
    foreign_end_[q] = end;
    // Thread q adds in place into the later threads' pebbles that no earlier thread reaches: its
    // contributions come first in list order there, and their own thread logs its own until the
    // barrier. Those an earlier thread reaches too it logs: then all of q's pebbles are in its
    // deferred zone (the earlier thread's pairs reach past them).
    shared_end_[q] = std::max(last, reach);
    reach = std::max(reach, end);
  }
  foreign_key_ = {list_.builds(), threads, static_cast<std::int64_t>(n)};
  // Room for every contribution a listed pair can log: both of a pair under a zone pebble (only
  // a zone's pairs log).
  zone_logs_.resize(threads);
  deferred_end_.resize(threads);
  for (int q = 0; q < threads; ++q) {
    const std::size_t zone_end = deferred_end_[q] = deferred_end_of(q);
    const std::size_t room = 2 * (off[zone_end] - off[split_[q]]);
    if (zone_logs_[q].adds.size() < room) zone_logs_[q].adds.resize(room);
  }
}

std::size_t DemSystem::deferred_end_of(int tid) const {
  // Its first pebbles up to the farthest partner of an earlier thread's pebbles. At least eight:
  // the kernel loads the owners' data eight pebbles at a time, and the unused lanes of the
  // previous thread's last load must not see pebbles that move meanwhile.
  const std::size_t first = split_[tid], last = split_[tid + 1];
  std::size_t end = tid > 0 ? first + 8 : first;
  for (int q = 0; q < tid; ++q) end = std::max(end, foreign_end_[q]);
  return std::min(end, last);
}

int DemSystem::prepare_sweep(int moved) {
  if (update_neighbors(moved) || !forces_valid_) alike_ = all_alike();
  const std::size_t n = particles_.size();
  const int threads = team_size(n);
  // A new split at every list build, and between builds once the threads' speeds are measured.
  if (foreign_key_ !=
          std::array<std::int64_t, 3>{list_.builds(), threads, static_cast<std::int64_t>(n)} ||
      (threads > 1 && thread_speeds_.resplit_due()))
    find_foreign_ends(threads);
  // Each thread adds straight into its own pebbles' force and torque but those of deferred
  // zones, whose contributions it logs (zone_logs_).
  thread_speeds_.prepare(threads);
  wall_force_buffer_.assign(threads, Vec3{});
  if (uses_vector_kernel() && pair_blocks_.size() != static_cast<std::size_t>(threads))
    pair_blocks_.resize(threads);
  if (wall_blocks_.size() != static_cast<std::size_t>(threads)) wall_blocks_.resize(threads);
  return threads;
}

PairInput DemSystem::pair_input(const ContactLaw& pl) {
  const auto& P = particles_;
  PairInput in;
  in.position = P.position.data(), in.velocity = P.velocity.data();
  in.angular_velocity = P.angular_velocity.data();
  in.radius = P.radius.data(), in.mass = P.mass.data(), in.pebbles = P.size();
  in.offsets = list_.offsets().data(), in.partner = list_.partners().data();
  in.pairs = list_.pair_count();
  in.history = list_.history().data();  // updated in place
  in.law = &pl, in.dt = settings_.time_step;
  in.force = P.force.data(), in.torque = P.torque.data();
  in.target = simd_target();
  if (alike_) {
    // R* and m* of every pair, by the formula of the reference contact: the same numbers.
    const EffectiveBody e = effective_body(P.radius[0], P.mass[0], P.radius[0], P.mass[0]);
    in.uniform = true;
    in.uniform_radius = P.radius[0];
    in.uniform_effective_radius = e.radius;
    in.uniform_effective_mass = e.mass;
  }
  return in;
}

WallInput DemSystem::wall_input(const ContactLaw& wl) const {
  const auto& P = particles_;
  return WallInput{P.velocity.data(),
                   P.angular_velocity.data(),
                   P.radius.data(),
                   P.mass.data(),
                   wall_history_.data(),
                   &wl,
                   settings_.time_step,
                   alike_,
                   alike_ ? P.radius[0] : 0.0,
                   alike_ ? P.mass[0] : 0.0,
                   simd_target()};
}

DemSystem::SweepThread DemSystem::begin_thread(int threads) {
  SweepThread s;
  s.tid = omp_get_thread_num();
  // Every pass of a step uses the same partition (contiguous blocks of the work, work_split, in
  // shares that follow the threads' measured speeds), so each thread keeps the same pebbles (and
  // their cache lines) from forces to kick to forces.
  std::tie(s.first, s.last) = thread_block(threads, s.tid);
  s.f = particles_.force.data();
  s.t = particles_.torque.data();
  // This thread's first pebbles up to `deferred_end` are partners of earlier threads' pebbles:
  // they are complete, and may move, only once those threads are done.
  s.deferred_end = threads > 1 ? deferred_end_[s.tid] : s.first;
  s.shared_end = threads > 1 ? shared_end_[s.tid] : s.last;
  if (threads > 1) s.log = zone_logs_[s.tid].adds.data();
  s.kicked = s.first;
  // A pebble with more partners than a sound bed allows (a blown-up bed): reported after the
  // sweep, found once per list for both kernels (the loops only keep within their buffers).
  s.too_many_partners = list_.max_partner_count() > max_partners;
  kick_input(s.kick);
  return s;
}

template <int half_kicks, bool drift>
void DemSystem::kick_block(SweepThread& s, std::size_t i1) {
  // Pebbles before i1 after their pairs and walls: no later contribution of this step reaches
  // them (a pair (i, j) is listed under i < j), and no later block reads them, so they are
  // kicked (and drifted) now, while their data is in the cache. In runs of eight pebbles (whole
  // vectors on every target); the others wait for the next block.
  if constexpr (half_kicks > 0) {
    const std::size_t from = std::max(s.kicked, s.deferred_end);
    const std::size_t to = i1 >= s.last ? s.last : from + (std::max(i1, from) - from) / 8 * 8;
    if (to <= from) return;
    const KickInput* vector = s.kick.target == SimdTarget::scalar ? nullptr : &s.kick;
    s.vmax2 = std::max(s.vmax2, kick_pebbles<half_kicks, drift>(from, to, vector));
    s.kicked = to;
  }
}

void DemSystem::add_walls(SweepThread& s, const std::uint32_t* first, const std::uint32_t* last,
                          const WallInput* walls) {
  // Found, evaluated back to back (independent contacts in a row overlap their square-root
  // chains), then added.
  WallBlock& hits = wall_blocks_[s.tid];
  hits.clear();
  for (const std::uint32_t* i = first; i != last; ++i) find_wall_hits(*i, hits);
  if (hits.size() == 0) return;
  if (walls)
    evaluate_wall_block(*walls, hits);
  else
    evaluate_wall_hits(hits);
  add_wall_hits(hits, s.f, s.t, s.wall_sum);
}

template <int half_kicks, bool drift>
void DemSystem::vector_sweep(SweepThread& s, const PairInput& pairs, const WallInput& walls) {
  // Blocks of whole pebbles with at most PairBlock::capacity listed pairs: the vector passes
  // evaluate the block's touching pairs, then the results are added pair by pair.
  const std::uint32_t* off = list_.offsets().data();
  const std::size_t n = particles_.size();
  const std::size_t prefetch_gap = list_.max_partner_gap() + 64;
  PairBlock& block = pair_blocks_[s.tid];
  PairInput block_input = pairs;  // with this thread's prefetch range
  static_assert(PairBlock::capacity >= max_partners, "a pebble's partners must fit a block");
  // The wall candidates from the block's first pebble on, past the deferred zone (its walls come
  // after the barrier); the blocks ascend, so a short walk finds each block's.
  const std::uint32_t* wall_at = wall_candidates(s.deferred_end, s.deferred_end).first;
  for (std::size_t i0 = s.first; i0 < s.last;) {
    // The most pebbles from i0 on whose listed pairs fit: the offsets ascend.
    const std::uint32_t* end = std::upper_bound(off + i0 + 1, off + s.last + 1,
                                                off[i0] + std::uint32_t{PairBlock::capacity});
    const std::size_t i1 = static_cast<std::size_t>(end - off) - 1;
    if (i1 == i0) {  // one pebble with more partners than a block holds: a blown-up bed
      ++i0;
      continue;
    }
    // Pebbles become partners j before they become owners i: the kernel fetches their data
    // into the cache one list gap ahead of the owners (the hardware prefetchers do not reach
    // that far), spread over its loop (a burst of misses would stall it).
    block_input.prefetch_first = std::min(n, i0 + prefetch_gap);
    block_input.prefetch_last = std::min(n, i1 + prefetch_gap);
    block_input.prefetch_own_last = s.last;
    // The wall slots of the next block's pebbles near a wall (a sparse pattern the hardware
    // does not follow).
    const std::uint32_t* const wall_end = walk_to(wall_at, i1);
    const std::uint32_t* const near_end = walk_to(wall_end, std::min(s.last, i1 + (i1 - i0)));
    for (const std::uint32_t* i = wall_end; i != near_end; ++i) {
      __builtin_prefetch(wall_feature_.data() + *i * max_wall_contacts, 1);
      __builtin_prefetch(wall_history_.data() + *i * max_wall_contacts, 1);
      __builtin_prefetch(wall_history_.data() + *i * max_wall_contacts + 3, 1);
    }
    evaluate_pair_block(block_input, i0, i1, block);
    if (i0 < s.deferred_end)
      log_pairs(s, block, pairs.uniform, pairs.history);
    else
      accumulate_pairs(block, pairs.uniform, s.f, s.t, pairs.history);
    add_walls(s, wall_at, wall_end, &walls);
    wall_at = wall_end;
    kick_block<half_kicks, drift>(s, i1);
    i0 = i1;
  }
}

template <bool tabled, bool mixed>
void DemSystem::scalar_pairs(SweepThread& s, std::size_t i0, std::size_t i1) {
  const auto& P = particles_;
  const Vec3 *x = P.position.data(), *v = P.velocity.data(), *w = P.angular_velocity.data();
  const double *rad = P.radius.data(), *mass = P.mass.data();
  const std::uint32_t* off = list_.offsets().data();
  const std::uint32_t* nbr = list_.partners().data();
  Vec3* hist = list_.history().data();
  Vec3 *f = s.f, *t = s.t;
  const std::size_t last = s.last, zone_end = s.deferred_end, shared_end = s.shared_end;
  const double dt = settings_.time_step;
  ContactLaw law = pebble_law_;  // a copy: constants that no store of the loop can alias
  const double* temp = temperature_.data();  // only read when tabled
  const std::uint8_t* kind = P.kind.data();  // only read when mixed
  const ContactLaw* laws = pair_laws_.data();
  const int kinds = kinds_;
  for (std::size_t i = i0; i < i1; ++i) {
    const ContactBody bi{x[i], v[i], w[i], rad[i], mass[i]};
    // Pass 1, branch-free: which list partners touch i (about two in three in a dense bed).
    std::uint32_t touching[max_partners];
    std::uint32_t count = 0;
    const std::uint32_t begin = off[i], end = off[i + 1];
    for (std::uint32_t k = begin; k < end && count < max_partners; ++k) {
      const std::uint32_t j = nbr[k];
      touching[count] = k;
      count += spheres_touch(bi.position, bi.radius, x[j], rad[j]) ? 1u : 0u;
    }
    // Pass 2: the reference contact on the touching pairs only; the others lose their history.
    std::uint32_t next_touching = 0;
    for (std::uint32_t k = begin; k < end; ++k) {
      if (next_touching >= count || touching[next_touching] != k) {
        hist[k] = Vec3{};
        continue;
      }
      ++next_touching;
      const std::uint32_t j = nbr[k];
      if constexpr (mixed)  // kinds of their own laws: the pair's E*, G*, e, mu (then mu(T))
        law = laws[kind[i] * kinds + kind[j]];
      if constexpr (tabled)
        law.friction = pebble_friction_(pair_contact_temperature(temp[i], temp[j]));
      const ContactResult c =
          pair_contact(law, bi, {x[j], v[j], w[j], rad[j], mass[j]}, hist[k], dt);
      hist[k] = c.history;
      // A deferred zone's pebble (this thread's or a later one's): logged (add_deferred).
      if (i < zone_end)
        s.log[s.logged++] = ZoneAdd{static_cast<std::uint32_t>(i), c.force, c.torque_i};
      else
        f[i] += c.force, t[i] += c.torque_i;
      if (j < zone_end || (j >= last && j < shared_end))
        s.log[s.logged++] = ZoneAdd{j, -c.force, c.torque_j};
      else
        f[j] -= c.force, t[j] += c.torque_j;
    }
  }
}

template <int half_kicks, bool drift>
void DemSystem::scalar_sweep(SweepThread& s) {
  constexpr std::size_t block_pebbles = 64;
  const std::uint32_t* wall_at = wall_candidates(s.deferred_end, s.deferred_end).first;
  for (std::size_t i0 = s.first; i0 < s.last; i0 += block_pebbles) {
    const std::size_t i1 = std::min(s.last, i0 + block_pebbles);
    if (per_kind_laws_ && pebble_law_.friction_tabled)
      scalar_pairs<true, true>(s, i0, i1);
    else if (per_kind_laws_)
      scalar_pairs<false, true>(s, i0, i1);
    else if (pebble_law_.friction_tabled)
      scalar_pairs<true, false>(s, i0, i1);
    else
      scalar_pairs<false, false>(s, i0, i1);
    const std::uint32_t* const wall_end = walk_to(wall_at, i1);  // the zone's after the barrier
    add_walls(s, wall_at, wall_end, nullptr);
    wall_at = wall_end;
    kick_block<half_kicks, drift>(s, i1);
  }
}

void DemSystem::log_pairs(SweepThread& s, const PairBlock& pairs, bool uniform, Vec3* history) {
  // accumulate_pairs's additions, in its order, but those to deferred zones' pebbles logged, bar
  // the later threads' that this thread adds first (SweepThread::shared_end).
  const PairBlock::Vectors& torque_j = uniform ? pairs.torque_i : pairs.torque_j;
  for (std::uint32_t q = 0; q < pairs.touching; ++q) {
    const auto i = static_cast<std::uint32_t>(pairs.owner[q]);
    const auto j = static_cast<std::uint32_t>(pairs.partner[q]);
    history[pairs.pair[q]] = pairs.history.at(q);
    const Vec3 force = pairs.force.at(q), ti = pairs.torque_i.at(q), tj = torque_j.at(q);
    // x - y is x + (-y) in IEEE arithmetic: the logged negations add the same numbers.
    if (i < s.deferred_end)
      s.log[s.logged++] = ZoneAdd{i, force, -ti};
    else
      s.f[i] += force, s.t[i] -= ti;
    if (j < s.deferred_end || (j >= s.last && j < s.shared_end))
      s.log[s.logged++] = ZoneAdd{j, -force, -tj};
    else
      s.f[j] -= force, s.t[j] -= tj;
  }
}

void DemSystem::add_deferred(int zone, std::size_t lo, std::size_t hi, Vec3* f, Vec3* t) const {
  // Thread q's contributions come from pairs under its pebbles, which precede the zone's
  // thread's: in thread order, then that thread's own, every pebble of the zone sums its pairs in
  // list order, as one thread does whatever the split (and whichever thread adds them).
  for (int q = 0; q <= zone; ++q) {
    const ZoneLog& log = zone_logs_[q];
    for (std::size_t r = 0; r < log.size; ++r) {
      const ZoneAdd& a = log.adds[r];
      if (a.pebble >= lo && a.pebble < hi) {
        f[a.pebble] += a.force;
        t[a.pebble] += a.torque;
      }
    }
  }
}

template <int half_kicks, bool drift>
void DemSystem::finish_zone(SweepThread& s, const SweepInput& in, int zone, std::size_t lo,
                            std::size_t hi) {
  add_deferred(zone, lo, hi, s.f, s.t);
  const auto [first, last] = wall_candidates(lo, hi);
  add_walls(s, first, last, in.vector_kernel ? &in.walls : nullptr);
  if constexpr (half_kicks > 0) {
    const KickInput* vector = s.kick.target == SimdTarget::scalar ? nullptr : &s.kick;
    s.vmax2 = std::max(s.vmax2, kick_pebbles<half_kicks, drift>(lo, hi, vector));
  }
}

template <int half_kicks, bool drift>
void DemSystem::finish_deferred(SweepThread& s, const SweepInput& in) {
  // Zone q's first half goes to thread q - 1, its second to thread q: no thread waits at the
  // step's end while another finishes a whole zone (thread 0 has none of its own).
  const auto middle = [&](int q) { return split_[q] + (deferred_end_[q] - split_[q]) / 2; };
  if (s.tid > 0) finish_zone<half_kicks, drift>(s, in, s.tid, middle(s.tid), s.deferred_end);
  if (s.tid + 1 < in.threads)
    finish_zone<half_kicks, drift>(s, in, s.tid + 1, split_[s.tid + 1], middle(s.tid + 1));
}

template <int half_kicks, bool drift>
void DemSystem::sweep_thread(SweepThread& s, const SweepInput& in, TeamBarrier& barrier) {
  // Both paths add the contributions in the same order, whatever the thread count and split:
  // per pebble every pair in list order (a pair adds to both its pebbles), then its walls.
  const auto start = std::chrono::steady_clock::now();
  if (in.vector_kernel)
    vector_sweep<half_kicks, drift>(s, in.pairs, in.walls);
  else
    scalar_sweep<half_kicks, drift>(s);
  // Any left: a pebble with too many partners ends no block.
  kick_block<half_kicks, drift>(s, s.last);
  if (in.threads > 1) {
    // How fast this thread got through its work (the next split's shares), then the deferred
    // zone, once every thread has logged what it adds there.
    const std::chrono::duration<double> busy = std::chrono::steady_clock::now() - start;
    thread_speeds_.record(s.tid, split_work_[s.tid], busy.count());
    zone_logs_[s.tid].size = s.logged;
    barrier.wait(in.spin);
    finish_deferred<half_kicks, drift>(s, in);
  }
  wall_force_buffer_[s.tid] = s.wall_sum;
}

template <int half_kicks, bool drift>
double DemSystem::sweep(int moved, bool initialised) {
  const int threads = prepare_sweep(moved);
  const ContactLaw pl = pebble_law_, wl = wall_law_;  // copies the kernels read
  const SweepInput in{pair_input(pl), wall_input(wl), uses_vector_kernel(), threads,
                      spin_gauge_.spin()};
  TeamBarrier barrier(threads);
  bool too_many_partners = false;
  double vmax2 = 0.0;
  // Before the team: a thread adds into the first pebbles of the next one in place.
  if (!initialised)
    for (std::size_t i = 0; i < particles_.size(); ++i) {
      particles_.force[i] = settings_.gravity * particles_.mass[i] + particles_.external_force[i];
      particles_.torque[i] = Vec3{};
    }
#pragma omp parallel num_threads(threads) reduction(|| : too_many_partners) reduction(max : vmax2)
  {
    SweepThread s = begin_thread(threads);
    sweep_thread<half_kicks, drift>(s, in, barrier);
    vmax2 = std::max(vmax2, s.vmax2);
    too_many_partners = too_many_partners || s.too_many_partners;
  }
  finish_sweep(too_many_partners);
  return vmax2;
}

void DemSystem::finish_sweep(bool too_many_partners) {
  if (too_many_partners)
    throw DemError(DemError::Cause::too_many_neighbours,
                   fmt::format("a pebble has more than {} neighbours at t = {:.6g} s: overlaps "
                               "became unphysical",
                               max_partners, time_),
                   settings_.time_step, rayleigh_step_);
  wall_force_ = Vec3{};
  for (const Vec3& w : wall_force_buffer_) wall_force_ += w;
  forces_valid_ = true;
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
  // Between list builds the steps run in one parallel region (run_team): no start and end of a
  // region per step.
  const bool team = team_size(particles_.size()) > 1 && !rebuild_every_step_;
  for (std::int64_t k = 0; k < n; ++k) {
    // A stop request (SIGINT/SIGTERM) ends the run with the step under way, the pebbles then
    // between steps, and the drivers write their results. That step's list build must not take
    // the request for one that came during it (and throw): it runs as part of finishing.
    const bool stopping = k + 1 < n && stop_requested();
    if (team && k + 1 < n && !stopping && moved == 0) {
      k += run_team(n - 1 - k, moved) - 1;
      continue;
    } else if (k + 1 < n && !stopping) {
      moved = advance_displacement_bound(sweep<2, true>(moved, true));
    } else {
      std::optional<FinishingScope> finishing;
      if (stopping) finishing.emplace();
      sweep<1, false>(moved, true);
    }
    time_ += settings_.time_step;
    ++steps_;
    if (stopping) break;
  }
}

// run_team (dem_team.cpp) runs whole steps.
template void DemSystem::sweep_thread<2, true>(SweepThread&, const SweepInput&, TeamBarrier&);

}  // namespace pebsim::dem
