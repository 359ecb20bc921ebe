#pragma once
/// The DEM engine: pebbles in a cavity, integrated by velocity Verlet with rotation.
///
/// One step: half kick, drift -> (rebuild the neighbour list if needed) -> forces (pairs, walls,
/// gravity, external) -> half kick, the kicks made per block of pebbles inside the force sweep
/// (docs/dem.md). Each thread adds into its own pebbles in place and into a buffer for the next
/// thread's first pebbles, added in a fixed order, so results are identical run to run for a fixed
/// thread count.
#include <array>
#include <cstdint>
#include <istream>
#include <limits>
#include <ostream>
#include <utility>
#include <vector>

#include "dem/contact_law.hpp"
#include "dem/neighbor_list.hpp"
#include "dem/pair_kernel.hpp"
#include "dem/particle_set.hpp"
#include "dem/team_barrier.hpp"
#include "dem/threads.hpp"
#include "geometry/cavity.hpp"

namespace pebsim::dem {

/// One pebble kind's contact coefficients (DemSettings::kind_contacts).
struct KindContact {
  double restitution = 0.5;       ///< e against its own kind
  double friction = 0.2;          ///< mu against its own kind
  double wall_restitution = 0.5;  ///< e against the walls
  double wall_friction = 0.2;     ///< mu against the walls
};

/// The value a case gives one unlike pair of kinds a, b itself (DemSettings::restitution_pairs,
/// friction_pairs): it holds for a-b and b-a contacts alike, in place of the pair rule.
struct KindPairValue {
  int a = 0, b = 0;  ///< the kinds (ParticleSet::kind), a != b
  double value = 0.0;
};

struct DemSettings {
  Material pebble_material;
  Material wall_material;
  ContactSettings pebble_contact;
  ContactSettings wall_contact;
  Vec3 gravity{0.0, 0.0, -9.81};  ///< [m/s^2]
  double time_step = 0.0;         ///< [s]; 0: default_time_step_fraction * Rayleigh step
  double skin = 0.0;              ///< neighbour skin [m]; 0: 0.1 * smallest diameter
  /// Spatial re-sort every this many list builds, and at the first build after additions
  /// (0: never).
  int sort_interval = 20;
  /// The pair and wall loops' instruction set (dem/pair_kernel.hpp): `automatic` the best vector
  /// target of this CPU, `scalar` the scalar loop. All give the same numbers.
  SimdTarget simd = SimdTarget::automatic;
  /// Added mass C_a rho_f [kg/m^3] of a pebble in a liquid (0: off): the kicks accelerate
  /// m + C_a rho_f V_p, while gravity acts on m and contacts see m (docs/dem.md, "Added mass").
  double added_mass_density = 0.0;
  /// The pebbles' uniform temperature [K] until set_temperatures (a coupled run's exchanges);
  /// read only with a friction table (then > 0), the contacts' temperature of a DEM-only run.
  double temperature = 0.0;
  /// Pebble kinds with their own contact material (docs/dem.md, "Pebble kinds"): kind k's
  /// Young's modulus and Poisson ratio (ParticleSet::kind indexes it); empty: every pebble is
  /// of pebble_material. A pair of kinds a, b contacts with E*, G* of the two materials
  /// (ContactLaw::make(a, b)). Kinds whose laws differ (material, restitution or friction) run
  /// the scalar loop (simd_target).
  std::vector<Material> kind_materials;
  /// Kind k's restitution and friction (empty: those of pebble_contact / wall_contact for every
  /// kind): against a pebble of its own kind, and against the walls. An unlike pair a, b takes
  /// kind_pair_value(kind_pair_rule, ...) of the two kinds' values; its damping coefficient
  /// follows from that restitution (with the pair's m* in the dashpot), its wall contact from
  /// the kind's wall values.
  std::vector<KindContact> kind_contacts;
  KindPairRule kind_pair_rule = KindPairRule::mean;
  /// Unlike pairs whose restitution / friction the case gives itself, overriding kind_pair_rule
  /// for those pairs (LIGGGHTS's coefficientRestitution / coefficientFriction peratomtypepair
  /// matrices); each pair at most once (a, b or b, a). A pair whose values are all the single
  /// law's keeps it (and the vector kernel).
  std::vector<KindPairValue> restitution_pairs, friction_pairs;
  /// The kinds' number fractions (or counts) and the seed of the draw (draw_kind): a restored
  /// pebble's kind is drawn again from its id (the checkpoint holds no kinds).
  std::vector<double> kind_fractions;
  std::vector<std::int64_t> kind_counts;  ///< exact counts per kind; empty: drawn by fraction
  std::uint64_t kind_seed = 1;
};

/// Largest stable fraction of the Rayleigh time step a case may request (SPEC section 3).
inline constexpr double max_time_step_fraction = 0.3;
inline constexpr double default_time_step_fraction = 0.15;

/// Rayleigh time step pi R sqrt(rho/G) / (0.1631 nu + 0.8766) for the smallest, densest pebble
/// (Li et al. 2005, Powder Technol. 156:177) [s].
double rayleigh_time_step(double radius, double density, const Material& m);

struct Energy {
  double translational = 0.0;  ///< sum 1/2 m v^2 [J]
  double rotational = 0.0;     ///< sum 1/2 I w^2
  double gravitational = 0.0;  ///< sum -m g . x
  double elastic = 0.0;        ///< Hertz normal springs + tangential springs
  double kinetic() const { return translational + rotational; }
  double total() const { return translational + rotational + gravitational + elastic; }
};

struct ContactStats {
  std::int64_t pair_contacts = 0;
  std::int64_t wall_contacts = 0;
  double max_overlap_over_radius = 0.0;
  double mean_coordination = 0.0;  ///< pebble-pebble contacts per pebble
  std::vector<int> coordination;   ///< per pebble
  /// The friction coefficient mu of the touching contacts (pebble-pebble and wall): smallest,
  /// mean, largest (0 without contacts).
  double min_friction = 0.0, mean_friction = 0.0, max_friction = 0.0;
};

/// The force the pebbles exert on the walls now, by wall [N]: the floor, the ceiling (when the
/// cavity has one: the paper core's outlet screen) and the side profile (cylinder, cones,
/// chute), with the number of touching contacts.
struct WallLoads {
  Vec3 floor, ceiling, side;
  std::int64_t floor_contacts = 0, ceiling_contacts = 0, side_contacts = 0;
};

class DemSystem {
 public:
  /// Throws pebsim::Error when a pebble lies outside the cavity or the time step is unstable.
  DemSystem(geometry::Cavity cavity, DemSettings settings, ParticleSet particles = {});

  /// Advances one time step.
  void step() { run(1); }
  /// Advances n steps (the same numbers as n calls of step(), in fewer passes over the pebbles),
  /// or fewer when a stop is requested (core/stop.hpp): then it ends with the step under way.
  void run(std::int64_t n);
  /// Appends pebbles (e.g. an insertion batch). Throws when one lies outside the cavity. The
  /// pebbles already in keep the forces of the current step (their contacts are not evaluated
  /// a second time); the new ones start from gravity and their external force.
  void add(const ParticleSet& more);
  /// Replaces every pebble's external force (e.g. the coolant's after an exchange): the force of
  /// the current step changes by the difference only, so no contact is evaluated twice in a step.
  void set_external_forces(const std::vector<Vec3>& external);
  /// A linear drag K_i (U_i - v_i) on every pebble, evaluated in every kick from the pebble's
  /// current velocity, implicitly (stable for any K dt / m; docs/dem.md, "Drag"): K_i [kg/s]
  /// (0: none) and U_i [m/s] are held until the next call (the coupling's frozen coolant).
  void set_drag(std::vector<double> coefficient, std::vector<Vec3> velocity);
  /// K_i of set_drag (empty: no drag set).
  const std::vector<double>& drag_coefficient() const { return drag_coefficient_; }
  /// Whether a contact's friction depends on its temperature (a friction table is given).
  bool friction_tabled() const { return pebble_law_.friction_tabled || wall_law_.friction_tabled; }
  /// Replaces every pebble's temperature [K] (e.g. its surface temperature after an exchange),
  /// held until the next call; the contacts of the current step keep their forces. Without a
  /// friction table nothing reads them and nothing is kept.
  void set_temperatures(const std::vector<double>& temperature);
  /// The pebbles' temperatures [K] the friction table reads (empty without a table).
  const std::vector<double>& temperatures() const { return temperature_; }
  /// The friction coefficient of a contact at temperature T [K] (constant without a table).
  double pebble_friction(double temperature) const;
  double wall_friction(double temperature) const;

  const ParticleSet& particles() const { return particles_; }
  /// Mutable access for body forces and test set-ups; call invalidate() after moving pebbles.
  ParticleSet& particles() { return particles_; }
  void invalidate() {
    forces_valid_ = false;
    displacement_bound_ = std::numeric_limits<double>::infinity();
  }

  const geometry::Cavity& cavity() const { return cavity_; }
  const DemSettings& settings() const { return settings_; }
  const ContactLaw& pebble_law() const { return pebble_law_; }
  const ContactLaw& wall_law() const { return wall_law_; }
  /// The law of a contact between pebbles of kinds a and b, and of a pebble of kind a with a wall
  /// (pebble_law() / wall_law() when the kinds share the single law).
  const ContactLaw& pair_law(int a, int b) const;
  const ContactLaw& kind_wall_law(int a) const;
  /// Whether the kinds' contact laws differ (material, restitution or friction): then the loops
  /// are scalar and take each contact's law from the kinds x kinds table.
  bool per_kind_laws() const { return per_kind_laws_; }
  double time_step() const { return settings_.time_step; }
  double rayleigh_step() const { return rayleigh_step_; }
  /// True when the pair loop runs the vector kernel.
  bool uses_vector_kernel() const;
  /// The target the pair and wall loops run: settings.simd resolved for this CPU (never
  /// automatic), or scalar for a contact option the vector kernel lacks (friction_cap = "total",
  /// a friction table).
  SimdTarget simd_target() const;
  double time() const { return time_; }
  std::int64_t steps() const { return steps_; }
  const NeighborList& neighbors() const { return list_; }

  Energy energy() const;
  /// Total force the walls exerted on the pebbles in the last force evaluation [N].
  Vec3 wall_force() const { return wall_force_; }
  ContactStats contact_stats() const;
  /// The wall contacts' forces at the current state (the reference wall contact with each
  /// contact's tangential history), on the walls.
  WallLoads wall_loads() const;
  /// Bytes held by the engine per pebble (particles, list, histories, buffers).
  double memory_bytes_per_pebble() const;

  /// Checkpoint of the whole dynamic state (pebbles, contact histories, neighbour list, clock):
  /// a system read back continues bit for bit as the one written. The cavity and settings are the
  /// case's; read_state() checks the pebble count and time step match.
  void write_state(std::ostream& os) const;
  void read_state(std::istream& is);

  /// Rebuild the neighbour list every step (for tests of history transfer).
  void set_rebuild_every_step(bool on) { rebuild_every_step_ = on; }
  /// Fixed shares of the work per thread (summing to 1, one per thread of the team) instead of
  /// the measured speeds (ThreadSpeeds), from the next split on; empty: measured again. For tests
  /// and benchmarks: no number of the results depends on the split.
  void set_thread_shares(std::vector<double> shares) { thread_speeds_.fix(std::move(shares)); }
  /// The steps run in a team region (run_team) so far, of steps(): the rest ran one region each.
  std::int64_t team_steps() const { return team_steps_; }

 private:
  static constexpr int max_wall_contacts = 4;
  static constexpr std::uint32_t max_partners = 128;  // list partners of one pebble (dense: ~4-8)
  /// One contribution of a pair to a pebble of a deferred zone, added after the sweep's middle
  /// barrier: f += force, t += torque.
  struct ZoneAdd {
    std::uint32_t pebble;
    Vec3 force, torque;
  };

  /// `moved`: whether some pebble moved past the list's skin (1), not (0), or unknown (-1);
  /// `initialised`: the caller already set force = gravity + external and torque = 0.
  void compute_forces(int moved = -1, bool initialised = false);
  /// One thread's part of a sweep: its pebbles, where their forces go, what it found.
  struct SweepThread {
    int tid = 0;
    std::size_t first = 0, last = 0;  ///< its pebbles
    /// [first, deferred_end): its deferred zone, partners of earlier threads' pebbles, complete
    /// only after those.
    std::size_t deferred_end = 0;
    /// [last, shared_end): later threads' pebbles that earlier threads' pairs reach too; it logs
    /// its contributions to them. Beyond, up to its farthest partner, it is the first to add to a
    /// pebble (list order) and adds in place: that pebble's thread logs its own until the barrier.
    std::size_t shared_end = 0;
    Vec3 *f = nullptr, *t = nullptr;  ///< forces and torques of all pebbles (its own in place)
    /// Its contributions to pebbles of deferred zones (its own, and later threads' before
    /// shared_end), in its order (zone_logs_[tid]); `logged` of them so far.
    ZoneAdd* log = nullptr;
    std::size_t logged = 0;
    Vec3 wall_sum;           ///< force of the walls on its pebbles
    double vmax2 = 0.0;      ///< largest v^2 of its kicks, or a bound on it (kick_pebbles)
    std::size_t kicked = 0;  ///< its pebbles before this one are kicked
    KickInput kick;          ///< for the vector kick (target scalar: none)
    bool too_many_partners = false;
  };

  /// What every thread of a sweep reads.
  struct SweepInput {
    PairInput pairs;
    WallInput walls;
    bool vector_kernel = false;
    int threads = 1;
    bool spin = false;  ///< the barrier may spin (SpinGauge)
  };

  /// compute_forces, and per block of pebbles, as soon as the block's forces are complete, the
  /// kick of kick_pebbles (none when half_kicks = 0); returns the largest v^2 of the kicks.
  template <int half_kicks, bool drift>
  double sweep(int moved, bool initialised);
  /// One thread's part of sweep(), from its SweepThread (begin_thread) on; waits at `barrier`
  /// for the other threads before it adds and kicks its deferred pebbles.
  template <int half_kicks, bool drift>
  void sweep_thread(SweepThread& s, const SweepInput& in, TeamBarrier& barrier);
  /// The rest of a sweep of more than one thread, after its middle barrier: the deferred zones'
  /// pebbles, each zone shared by its thread (the second half) and the thread before it (the
  /// first half), as finish_zone.
  template <int half_kicks, bool drift>
  void finish_deferred(SweepThread& s, const SweepInput& in);
  /// Pebbles [lo, hi) of thread `zone`'s deferred zone, on thread s: what every thread logged for
  /// them (add_deferred), their walls and their kick.
  template <int half_kicks, bool drift>
  void finish_zone(SweepThread& s, const SweepInput& in, int zone, std::size_t lo, std::size_t hi);
  /// The serial end of a sweep: fails on a pebble with too many partners; the wall force.
  void finish_sweep(bool too_many_partners);
  /// Up to `steps` whole steps (a sweep with the closing and opening kicks each) in one
  /// parallel region, while no list build is due: the same steps as one sweep each, without a
  /// region's start and end per step (its threads meet at a TeamBarrier). Needs `moved` = 0 and
  /// valid forces; returns the steps done (at least one) and sets `moved` for the next step
  /// (1: a rebuild is due). Ends early on a stop request.
  std::int64_t run_team(std::int64_t steps, int& moved);
  /// The serial start of a sweep (list, buffers, blocks); returns the thread count.
  int prepare_sweep(int moved);
  /// What the vector pair kernel reads, with law `pl` (alike pebbles: R* and m* precomputed).
  PairInput pair_input(const ContactLaw& pl);
  /// What the vector wall kernel reads, with law `wl`.
  WallInput wall_input(const ContactLaw& wl) const;
  /// The calling thread's SweepThread.
  SweepThread begin_thread(int threads);
  /// The thread's pebbles with the vector kernels, block by block, each kicked when complete.
  template <int half_kicks, bool drift>
  void vector_sweep(SweepThread& s, const PairInput& pairs, const WallInput& walls);
  /// The thread's pebbles with the reference contact (dem/contact.hpp), block by block.
  template <int half_kicks, bool drift>
  void scalar_sweep(SweepThread& s);
  /// The listed pairs of pebbles [i0, i1) with the reference contact, added to both pebbles
  /// (`tabled`: mu of each contact from the friction table at its temperature).
  template <bool tabled, bool mixed>
  void scalar_pairs(SweepThread& s, std::size_t i0, std::size_t i1);
  /// The wall contacts of the wall candidates [first, last) (of wall_candidates_): found,
  /// evaluated (`walls`: by the vector kernel, null: by the reference contact), added.
  void add_walls(SweepThread& s, const std::uint32_t* first, const std::uint32_t* last,
                 const WallInput* walls);
  /// Kicks the thread's pebbles up to i1 not kicked yet but the deferred ones (as kick_pebbles),
  /// in whole runs of eight pebbles but at the end of its pebbles, keeping the largest v^2.
  template <int half_kicks, bool drift>
  void kick_block(SweepThread& s, std::size_t i1);
  /// Adds a block's pairs (evaluated into `pairs`) as accumulate_pairs does, but logs the
  /// contributions to pebbles of deferred zones (the thread's own and later threads') instead.
  void log_pairs(SweepThread& s, const PairBlock& pairs, bool uniform, Vec3* history);
  /// Adds to pebbles [lo, hi) of thread `zone`'s deferred zone what every thread logged for them,
  /// in thread order (so in the order of the pairs' lower pebbles, the list's order).
  void add_deferred(int zone, std::size_t lo, std::size_t hi, Vec3* f, Vec3* t) const;
  /// `half_kicks` half kicks of the velocities of pebbles [first, last), then with `drift` the
  /// drift and the body forces; returns the largest v^2 of the drift, or the vector kick's bound
  /// on it (infinite on NaN). With `vector` (kick_input) whole vectors of pebbles by
  /// kick_vectors, the rest by kick_scalar: the same numbers.
  template <int half_kicks, bool drift>
  double kick_pebbles(std::size_t first, std::size_t last, const KickInput* vector);
  /// The scalar loop of kick_pebbles.
  template <int half_kicks, bool drift>
  double kick_scalar(std::size_t first, std::size_t last);
  /// Fills `in` with what kick_vectors reads, on the kick's target (resolve_simd_target of
  /// [dem] simd, whatever the contact law: the kick has no law); false, with only the target
  /// set, where that is scalar.
  bool kick_input(KickInput& in);
  /// kick_pebbles over all pebbles.
  template <int half_kicks, bool drift>
  double kick();
  /// Adds a drift with largest speed^2 `vmax2` to displacement_bound_; returns `moved` for
  /// compute_forces: 0 when no pebble can have moved past the skin, -1 when it must be checked.
  int advance_displacement_bound(double vmax2);
  /// `moved` for a displacement bound `bound`: 0 when it is safely below skin / 2, else -1.
  int moved_within(double bound) const;
  /// split_ (with the shares of thread_speeds_), foreign_end_, shared_end_,
  /// deferred_end_ and the zone logs' sizes for the current list and `threads`: at every list
  /// build, and between builds when ThreadSpeeds::resplit_due.
  void find_foreign_ends(int threads);
  /// One past the deferred zone of thread `tid` (valid foreign_end_ and split_).
  std::size_t deferred_end_of(int tid) const;
  /// The pebbles [first, last) of thread `tid` of `threads`: split_ when it is for the current
  /// list, else equal blocks.
  std::pair<std::size_t, std::size_t> thread_block(int threads, int tid) const;
  /// Appends pebble i's wall contacts to `hits` (and keeps its history slots).
  void find_wall_hits(std::size_t i, WallBlock& hits);
  /// The reference wall contact (dem/contact.hpp): fills the results of `hits`.
  void evaluate_wall_hits(WallBlock& hits) const;
  /// Adds the results of `hits` to the forces f, torques t and wall_sum, and stores their
  /// histories.
  void add_wall_hits(const WallBlock& hits, Vec3* f, Vec3* t, Vec3& wall_sum);
  /// Rebuilds the list when needed (`moved` as in compute_forces); true when it did.
  bool update_neighbors(int moved);
  /// True when all pebbles have the same radius and mass.
  bool all_alike() const;
  void find_wall_candidates();
  /// drag_push_ and drag_shrink_ from the drag arrays and the masses (after any change of them).
  void derive_drag();
  /// Derives the time step, skin and Rayleigh step; fails on unstable dt or pebbles outside.
  void configure();
  /// The Rayleigh step of the smallest radius and largest density with the stiffest-shear
  /// material (pebble_material, or the smallest over kind_materials) [s].
  double rayleigh_of(double r_min, double rho_max) const;
  /// The per-kind laws (per_kind_laws_); checks the pebbles' kinds.
  void set_up_kinds();
  /// The contact settings of a kinds a, b pair and of kind a at a wall (settings_'s with the
  /// kinds' restitution and friction).
  ContactSettings kind_pair_settings(int a, int b) const;
  ContactSettings kind_wall_settings(int a) const;

  geometry::Cavity cavity_;
  DemSettings settings_;
  ParticleSet particles_;
  ContactLaw pebble_law_, wall_law_;
  bool per_kind_laws_ = false;
  int kinds_ = 1;
  std::vector<ContactLaw> pair_laws_;              // kinds_ x kinds_ (per_kind_laws_ only)
  std::vector<ContactLaw> wall_laws_;              // per kind (per_kind_laws_ only)
  FrictionTable pebble_friction_, wall_friction_;  // empty: constant friction
  std::vector<double> temperature_;                // per pebble, only with a friction table [K]
  double rayleigh_step_ = 0.0;
  NeighborList list_;
  std::vector<int> wall_feature_;   // max_wall_contacts slots per pebble, -1 = free
  std::vector<Vec3> wall_history_;  // tangential history per slot
  // The pebbles within radius + skin of a wall at the last list build, ascending: the sweep's
  // wall search visits only them (no per-pebble branch).
  std::vector<std::uint32_t> wall_candidates_;
  /// wall_candidates_ in [i0, i1).
  std::pair<const std::uint32_t*, const std::uint32_t*> wall_candidates(std::size_t i0,
                                                                        std::size_t i1) const;
  /// The first of wall_candidates_ from `at` on that is >= i: a walk, for the sweep's blocks
  /// (they ascend, a few candidates each; two binary searches per block cost more).
  const std::uint32_t* walk_to(const std::uint32_t* at, std::size_t i) const {
    const std::uint32_t* end = wall_candidates_.data() + wall_candidates_.size();
    while (at != end && *at < i) ++at;
    return at;
  }
  // Per thread: its contributions to the pebbles of deferred zones, in its sweep's order, sized
  // at each split for every listed pair that can contribute (so no allocation in the sweep).
  struct ZoneLog {
    std::vector<ZoneAdd> adds;
    std::size_t size = 0;  // written this sweep
  };
  std::vector<ZoneLog> zone_logs_;
  std::vector<std::size_t> shared_end_;     // per thread: SweepThread::shared_end
  std::vector<std::size_t> deferred_end_;   // per thread: deferred_end_of, at the split
  std::vector<double> split_work_;          // per thread: its block's work (work_split's units)
  std::vector<std::uint64_t> pebble_work_;  // pebble_work of the list, for the key {builds, n}
  std::array<std::int64_t, 2> pebble_work_key_{-1, 0};
  ThreadSpeeds thread_speeds_;
  // Per thread: one past the farthest partner of its pebbles (at least its own end); the pebbles
  // of later threads below it get contributions from it. Valid for the key {builds, threads, n}.
  std::vector<std::size_t> foreign_end_;
  std::vector<std::size_t> split_;  // thread q's pebbles: [split_[q], split_[q + 1])
  std::array<std::int64_t, 3> foreign_key_{-1, 0, 0};
  std::vector<Vec3> wall_force_buffer_;  // per thread
  std::vector<PairBlock> pair_blocks_;   // per thread, for the vector kernel
  std::vector<WallBlock> wall_blocks_;   // per thread
  Vec3 wall_force_;
  std::vector<double> drag_coefficient_;  // K_i of set_drag (empty: none), per pebble
  std::vector<Vec3> drag_velocity_;       // U_i of set_drag
  // Derived from them (derive_drag): K_i U_i and 1 / (1 + dt/2 K_i / m_i), so that the kick
  // neither multiplies nor divides for the drag (the same numbers as computing them in it).
  std::vector<Vec3> drag_push_;
  std::vector<double> drag_shrink_;
  double time_ = 0.0;
  std::int64_t steps_ = 0;
  std::int64_t team_steps_ = 0;
  bool forces_valid_ = false;
  bool has_external_ = true;  // some external force is nonzero (set by run())
  // No pebble moved farther than this since the last list build [m] (infinite: unknown).
  double displacement_bound_ = std::numeric_limits<double>::infinity();
  bool alike_ = false;  // all_alike(), refreshed at every list build and invalidate()
  bool rebuild_every_step_ = false;
  SpinGauge spin_gauge_;  // whether the team's barriers may spin
};

}  // namespace pebsim::dem
