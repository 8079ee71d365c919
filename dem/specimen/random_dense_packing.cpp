#include "specimen/random_dense_packing.h"

#include "engine/simulation.h"
#include "specimen/bonding.h"
#include "specimen/contact_pairs.h"
#include "specimen/seeding.h"

#include <fmt/core.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <memory>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace rockdem {

SimulationParams RandomDensePackingParams::default_engine() {
  SimulationParams p;
  p.contact.friction = 0.1;
  p.integration.rotation = true;
  p.integration.local_damping = 0.7;
  p.integration.adapt_dt = true;
  // 0.9 of the critical step, which includes the dashpot factor (0.48 at e = 0.015): about the step of the
  // former undamped 0.5 (validation/stability runs 0.9 x critical stably).
  p.integration.safety = 0.9;
  p.integration.track_energy = false;
  return p;
}

std::string RandomDensePackingParams::to_toml() const {
  return fmt::format(
             "[specimen]\npacking = \"random_dense\"\nbox_lo = [{:.17g}, {:.17g}, {:.17g}]\n"
             "box_hi = [{:.17g}, {:.17g}, {:.17g}]\ntarget_porosity = {:.17g}\ninitial_radius_factor = {:.17g}\n"
             "growth_stages = {}\nsteps_per_stage = {}\nunbalanced_tolerance = {:.17g}\nlocked_in_stress = {:.17g}\n"
             "stress_tolerance = {:.17g}\nfloater_min_contacts = {}\nremove_floaters = {}\n"
             "bond_gap_tolerance = {:.17g}\nbond = {}\nseed = {}\nmax_steps = {}\n"
             "[specimen.engine]\ndensity = {:.17g}\ncontact_law = \"{}\"\nyoungs_modulus = {:.17g}\n"
             "stiffness_ratio = {:.17g}\nfriction = {:.17g}\nrestitution = {:.17g}\nlocal_damping = {:.17g}\n"
             "safety = {:.17g}\n",
             box.lo.x(), box.lo.y(), box.lo.z(), box.hi.x(), box.hi.y(), box.hi.z(), target_porosity,
             initial_radius_factor, growth_stages, steps_per_stage, unbalanced_tolerance, locked_in_stress,
             stress_tolerance, floater_min_contacts, remove_floaters ? "true" : "false",
             bond_gap_tolerance, bond ? "true" : "false", seed, max_steps, engine.density, engine.contact.law,
             engine.contact.youngs_modulus, engine.contact.stiffness_ratio, engine.contact.friction,
             engine.contact.restitution, engine.integration.local_damping, engine.integration.safety) +
         sizes.to_toml() + (bond ? strengths.to_toml() : std::string());
}

namespace {

constexpr double kPi = std::numbers::pi;

void check(const RandomDensePackingParams& p) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("random dense packing: " + what); };
  if ((p.box.size().array() <= 0.0).any()) fail("the box has no volume");
  if (!(p.target_porosity > 0.2 && p.target_porosity < 0.9))
    fail(fmt::format("target_porosity {} is outside (0.2, 0.9)", p.target_porosity));
  if (!(p.initial_radius_factor > 0.0 && p.initial_radius_factor <= 1.0))
    fail(fmt::format("initial_radius_factor {} is outside (0, 1]", p.initial_radius_factor));
  if (p.growth_stages < 1 || p.steps_per_stage < 1) fail("growth_stages and steps_per_stage must be >= 1");
  if (!(p.unbalanced_tolerance > 0.0)) fail("unbalanced_tolerance must be > 0");
  if (!(p.locked_in_stress > 0.0) || !(p.stress_tolerance > 0.0 && p.stress_tolerance < 1.0))
    fail("locked_in_stress must be > 0 and stress_tolerance in (0, 1)");
  if (!(p.bond_gap_tolerance >= 0.0)) fail("bond_gap_tolerance must be >= 0");
}

// Radii (final size) until the spheres' volume reaches (1 - porosity) V_box: the first n draws of the Sizes
// stream (particle_sizes.h), n the smallest count that reaches it.
std::vector<double> radii_for_porosity(const RandomDensePackingParams& p) {
  const double solid = (1.0 - p.target_porosity) * p.box.size().prod();
  const double rmin = 0.5 * p.sizes.lower_factor * p.sizes.mean_diameter;
  const auto bound = static_cast<std::size_t>(std::ceil(solid / (4.0 / 3.0 * kPi * rmin * rmin * rmin))) + 1;
  std::vector<double> r = sample_radii(p.sizes, bound, p.seed);
  double v = 0.0;
  std::size_t n = 0;
  while (n < r.size() && v < solid) v += 4.0 / 3.0 * kPi * std::pow(r[n++], 3);
  r.resize(n);
  return r;
}

// Random sequential addition: centres uniform in the box shrunk by each radius, retried until the sphere
// overlaps none placed before (cell grid of edge 2 r_max). Deterministic from the Positions stream.
std::vector<Vec3> place_without_overlap(const std::vector<double>& r, const Box& box, std::uint64_t seed) {
  const double rmax = *std::max_element(r.begin(), r.end());
  const double cell = 2.0 * rmax;
  const Vec3 size = box.size();
  std::array<long, 3> dims{};
  for (int k = 0; k < 3; ++k) dims[static_cast<std::size_t>(k)] = std::max(1L, static_cast<long>(size[k] / cell));
  auto coord = [&](double x, int k) {
    const auto ku = static_cast<std::size_t>(k);
    return std::clamp(static_cast<long>((x - box.lo[k]) / size[k] * static_cast<double>(dims[ku])), 0L, dims[ku] - 1);
  };
  std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(dims[0] * dims[1] * dims[2]));
  GslRng rng = make_rng(derive_seed(seed, StreamTag::Positions));
  std::vector<Vec3> x(r.size());
  constexpr int kTries = 100000;
  for (std::size_t i = 0; i < r.size(); ++i) {
    bool placed = false;
    for (int t = 0; t < kTries && !placed; ++t) {
      Vec3 c;
      for (int k = 0; k < 3; ++k) c[k] = box.lo[k] + r[i] + gsl_rng_uniform(rng.get()) * (size[k] - 2.0 * r[i]);
      const long cx = coord(c.x(), 0), cy = coord(c.y(), 1), cz = coord(c.z(), 2);
      placed = true;
      for (long z = std::max(cz - 1, 0L); placed && z <= std::min(cz + 1, dims[2] - 1); ++z)
        for (long y = std::max(cy - 1, 0L); placed && y <= std::min(cy + 1, dims[1] - 1); ++y)
          for (long xx = std::max(cx - 1, 0L); placed && xx <= std::min(cx + 1, dims[0] - 1); ++xx)
            for (std::uint32_t j : cells[static_cast<std::size_t>((z * dims[1] + y) * dims[0] + xx)])
              if ((x[j] - c).squaredNorm() < (r[i] + r[j]) * (r[i] + r[j])) {
                placed = false;
                break;
              }
      if (placed) {
        x[i] = c;
        cells[static_cast<std::size_t>((cz * dims[1] + cy) * dims[0] + cx)].push_back(static_cast<std::uint32_t>(i));
      }
    }
    if (!placed)
      throw std::runtime_error(fmt::format(
          "random dense packing: could not place particle {} of {} without overlap; lower initial_radius_factor", i,
          r.size()));
  }
  return x;
}

class Genesis {
 public:
  Genesis(const RandomDensePackingParams& p, RandomDensePackingReport& rep) : p_(p), rep_(rep) {}

  Specimen run() {
    const auto t0 = std::chrono::steady_clock::now();
    check(p_);
    final_r_ = radii_for_porosity(p_);
    rep_.particles_placed = final_r_.size();
    rep_.radius_scale = p_.initial_radius_factor;
    std::vector<double> r0(final_r_.size());
    for (std::size_t i = 0; i < r0.size(); ++i) r0[i] = p_.initial_radius_factor * final_r_[i];

    Specimen loose;
    loose.position = place_without_overlap(r0, p_.box, p_.seed);
    loose.radius = r0;
    loose.id.resize(r0.size());
    std::iota(loose.id.begin(), loose.id.end(), 0u);
    loose.box = p_.box;
    sim_ = std::make_unique<Simulation>(loose, p_.engine);
    rep_.threads = sim_->threads();
    add_walls();

    // Growth to the final radii (seed 001 "particle growing").
    for (int s = 1; s <= p_.growth_stages; ++s) {
      const double f = p_.initial_radius_factor + (1.0 - p_.initial_radius_factor) * s / p_.growth_stages;
      for (std::size_t k = 0; k < sim_->size(); ++k) sim_->set_radius(k, f * final_r_[sim_->id(k)]);
      rep_.radius_scale = f;
      zero_velocities();
      advance(p_.steps_per_stage, "growth");
      // Jammed before the target porosity: the stress installation takes over from here (growing on
      // would only pile up overlaps). Jammed: as many contacts as a frictional packing needs to be rigid;
      // the wall stress is no test, since loose particles flying into the walls load them too.
      if (mean_contacts() >= kJammedContacts) break;
    }
    // Still loose at the target porosity (too few contacts, or too little stress for a jammed packing): go
    // on growing by 0.5 % of the radius per stage until it jams.
    while (mean_contacts() < kJammedContacts || wall_stress().mean() < 0.5 * p_.locked_in_stress) {
      for (std::size_t k = 0; k < sim_->size(); ++k) sim_->set_radius(k, sim_->radius(k) * 1.005);
      rep_.radius_scale *= 1.005;
      zero_velocities();
      advance(p_.steps_per_stage, "growth beyond the target porosity");
    }
    spdlog::debug("genesis: growth done after {} steps, mean wall stress {:.4g} Pa", rep_.steps, wall_stress().mean());
    install_stress();

    Specimen s = sim_->to_specimen();
    rep_.unbalanced_ratio = sim_->unbalanced_force_ratio();
    // Floaters: fewer than floater_min_contacts touching contacts, walls included (a particle held by a
    // platen or side wall is loaded in genesis), counted once (removing one does not make its neighbours floaters).
    std::vector<char> floater(s.size(), 0);
    for (std::size_t k = 0; k < sim_->size(); ++k)
      if (sim_->contact_count(k) < p_.floater_min_contacts) floater[k] = 1;
    rep_.floaters_found = static_cast<std::size_t>(std::count(floater.begin(), floater.end(), 1));
    if (p_.remove_floaters) {
      remove_particles(s, floater);
      rep_.floaters_removed = rep_.floaters_found;
    }
    sim_.reset();
    finish(s);
    rep_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return s;
  }

 private:
  void add_walls() {
    const Box& b = p_.box;
    for (int k = 0; k < 3; ++k) {
      Vec3 n = Vec3::Zero();
      n[k] = 1.0;
      sim_->add_wall(b.lo, n);   // walls 2k: x, y low side walls; z: bottom platen
      sim_->add_wall(b.hi, -n);  // walls 2k + 1: high side walls; z: top platen
    }
  }

  void advance(std::int64_t n, const char* stage) {
    if (rep_.steps + n > p_.max_steps)
      throw std::runtime_error(fmt::format("random dense packing: {} steps used up during {} (max_steps)",
                                           p_.max_steps, stage));
    sim_->step(n);
    rep_.steps += n;
  }

  // Touching contacts per particle (a sphere-wall contact counts for the sphere only; approximately
  // 2 (sphere-sphere + sphere-wall) / N).
  double mean_contacts() const {
    return 2.0 * static_cast<double>(sim_->touching_contacts()) / static_cast<double>(sim_->size());
  }
  // A frictional sphere packing needs about 4 contacts per particle to be rigid (frictionless: 6, the
  // isostatic limits); below that the packing is loose and may grow fast.
  static constexpr double kJammedContacts = 4.0;

  // Quasi-static genesis: after each change of the radii the kinetic energy of the previous stage is
  // dropped, so that particles move only as the new overlaps push them.
  void zero_velocities() {
    for (std::size_t k = 0; k < sim_->size(); ++k) sim_->set_velocity(k, Vec3::Zero());
  }

  // Compressive mean normal stress on the pairs of walls normal to x, y, z.
  Vec3 wall_stress() const {
    const Vec3 size = p_.box.size();
    const Vec3 area(size.y() * size.z(), size.x() * size.z(), size.x() * size.y());
    Vec3 s;
    for (int k = 0; k < 3; ++k)
      s[k] = 0.5 * (sim_->wall_normal_force(static_cast<std::size_t>(2 * k)) +
                    sim_->wall_normal_force(static_cast<std::size_t>(2 * k + 1))) / area[k];
    return s;
  }

  // d(mean stress) / d(radius strain) if all overlaps grew affinely: scaling radii by (1 + eps) with centres
  // fixed adds eps L to each overlap (L = R_i + R_j, or R at a wall), so by Love's formula
  // sigma = (1 / 3V) sum_c F_c L_c the mean stress grows by (eps / 3V) sum_c Kn_c L_c^2, with
  // Kn = pi D E / 4 (seed 001; D = R_i + R_j, or 2R at a wall). Non-affine relaxation makes the real
  // response softer, so steps computed from it undershoot and the iteration approaches from one side.
  double affine_stiffness() const {
    const ParticleStore& ps = sim_->particles();
    const double kn_per_d = kPi * p_.engine.contact.youngs_modulus / 4.0;
    double sum = 0.0;
    for (const NearPair& c : near_pairs(ps.x, ps.r, 0.0)) {
      const double l = ps.r[c.i] + ps.r[c.j];
      sum += kn_per_d * l * l * l;
    }
    for (std::size_t k = 0; k < ps.size(); ++k)
      for (int a = 0; a < 3; ++a)
        for (double d : {ps.x[k][a] - p_.box.lo[a], p_.box.hi[a] - ps.x[k][a]})
          if (d < ps.r[k]) sum += kn_per_d * 2.0 * ps.r[k] * ps.r[k] * ps.r[k];
    return sum / (3.0 * p_.box.size().prod());
  }

  // Isotropic stress installation (Potyondy & Cundall 2004, section 3.1 step 2): all radii scaled by a
  // common factor (centres kept), driven by a servo on the mean wall stress. Every kChunk steps the radii
  // are scaled by 1 + eps, eps = kGain (sigma0 - sigma) / K, with K = d sigma / d eps of an affine
  // scaling (affine_stiffness; the real response is softer, so the loop is overdamped), and
  // |eps| <= kMaxEps so that a loose packing jams gently. Done when the stress is within the tolerance
  // and the unbalanced-force ratio below its tolerance at the same time.
  void install_stress() {
    constexpr std::int64_t kChunk = 50;
    constexpr double kGain = 0.5;
    constexpr double kMaxEps = 2e-4;
    constexpr int kStiffnessEvery = 10;  // chunks between updates of K (a pair search)
    constexpr int kZeroVelocityEvery = 20;
    const double target = p_.locked_in_stress;
    double k = 0.0;
    for (std::int64_t chunk = 0;; ++chunk) {
      const double sigma = wall_stress().mean();
      const bool stress_ok = std::abs(sigma - target) <= p_.stress_tolerance * target;
      if (stress_ok && sim_->unbalanced_force_ratio() < p_.unbalanced_tolerance) break;
      if (chunk % kStiffnessEvery == 0) k = affine_stiffness();
      // A loose packing grows ten times faster.
      const double cap = mean_contacts() < kJammedContacts ? 10.0 * kMaxEps : kMaxEps;
      const double eps = k > 0.0 ? std::clamp(kGain * (target - sigma) / k, -kMaxEps, cap) : cap;
      for (std::size_t i = 0; i < sim_->size(); ++i) sim_->set_radius(i, sim_->radius(i) * (1.0 + eps));
      rep_.radius_scale *= 1.0 + eps;
      // Rattlers and loose particles keep their speed between contacts (no damping acts on a free
      // particle); stopping everything now and then lets the unbalanced-force ratio fall (quasi-static).
      if (chunk % kZeroVelocityEvery == 0) zero_velocities();
      advance(kChunk, "stress installation");
      ++rep_.stress_iterations;
      if (chunk % 20 == 0)
        spdlog::debug("genesis: stress chunk {} sigma {:.4g} k {:.4g} eps {:.4g} ratio {:.3g} steps {}", chunk, sigma, k,
                      eps, sim_->unbalanced_force_ratio(), rep_.steps);
    }
    rep_.wall_stress = wall_stress();
    rep_.locked_in_stress = rep_.wall_stress.mean();
  }

  // Renumbering in id order, bonds, provenance, metrics.
  void finish(Specimen& s) {
    std::vector<std::size_t> order(s.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s.id[a] < s.id[b]; });
    Specimen sorted;
    for (std::size_t k : order) {
      sorted.id.push_back(s.id[k]);
      sorted.position.push_back(s.position[k]);
      sorted.radius.push_back(s.radius[k]);
    }
    s = std::move(sorted);
    s.box = p_.box;
    const double tol = p_.bond_gap_tolerance * p_.sizes.mean_diameter;
    std::iota(s.id.begin(), s.id.end(), 0u);  // ids 0..N-1 after removal, in the original order
    if (p_.bond) bond_near_pairs(s, tol, p_.strengths, p_.seed);
    s.provenance = {"random_dense", p_.seed, p_.to_toml(), code_version()};
    rep_.metrics = measure_specimen(s, tol, p_.floater_min_contacts);
  }

  const RandomDensePackingParams& p_;
  RandomDensePackingReport& rep_;
  std::vector<double> final_r_;
  std::unique_ptr<Simulation> sim_;
};

}  // namespace

Specimen random_dense_packing(const RandomDensePackingParams& params, RandomDensePackingReport* report) {
  RandomDensePackingReport local;
  RandomDensePackingReport& rep = report ? *report : local;
  rep = RandomDensePackingReport{};
  return Genesis(params, rep).run();
}

}  // namespace rockdem
