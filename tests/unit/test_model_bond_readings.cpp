// The bonded-pair readings the papers leave open (theory.md eqs. 6-10), each against a closed form on one
// or two spheres:
//   - pair_stiffness = bond_only: one spring pair with the contact's Kn in tension and compression alike;
//     at the break the contact takes over the bond's force without a jump (eq. 7);
//   - the moment weight beta of the strength check (eq. 8);
//   - the platens' own stiffness (eq. 9);
//   - local damping of the spins (eq. 10): the peak spin of a twisting oscillator falls by
//     sqrt((1 - alpha) / (1 + alpha)) every half period, and the work it does closes the energy balance.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/simulation.h"

namespace rockdem {
namespace {

constexpr double kR = 3.5e-3;  // m
constexpr double kE = 150e9;   // Pa, particle modulus
constexpr double kSigma = 50e6, kTau = 125e6;
constexpr double kDt = 1e-7;  // s; both spheres are driven, so no critical step applies
const double kKn = M_PI * (2 * kR) * kE / 4;  // the contact's Kn of the pair (seed 001)
const double kA = M_PI * kR * kR;             // bond area at lambda-bar = 1

struct Pair {
  std::unique_ptr<Simulation> sim;
  std::size_t a = 0, b = 0;
};

// Two equal spheres along x with overlap delta0 (< 0: a gap), bonded, both driven.
Pair make_pair(double delta0, PairStiffness mode, double sigma = kSigma, double tau = kTau) {
  Specimen s;
  s.id = {10, 20};
  s.position = {Vec3::Zero(), Vec3(2 * kR - delta0, 0, 0)};
  s.radius = {kR, kR};
  s.bonds = {{10, 20, sigma, tau}};
  SimulationParams p;
  p.integration.dt = kDt;
  p.contact.youngs_modulus = kE;
  p.bond.pair_stiffness = mode;
  p.bond.youngs_modulus = 10.9e9;  // parallel only
  Pair out;
  out.sim = std::make_unique<Simulation>(s, p);
  out.a = out.sim->index_of(10);
  out.b = out.sim->index_of(20);
  out.sim->set_fixed(out.a, true);
  out.sim->set_fixed(out.b, true);
  return out;
}

double overlap(const Pair& p) { return 2 * kR - (p.sim->position(p.b) - p.sim->position(p.a)).norm(); }

// Moves b along x at speed v (> 0: apart) for n steps, then holds it for one step (no dashpot force when read).
void pull(Pair& p, double v, std::int64_t n) {
  p.sim->set_velocity(p.b, Vec3(v, 0, 0));
  p.sim->step(n);
  p.sim->set_velocity(p.b, Vec3::Zero());
  p.sim->step(1);
}

TEST(BondOnly, OneSpringWithTheContactsKnInTensionAndCompression) {
  // Touching at bonding: the bond takes over the contact's force Kn delta0; from there the pair's normal force
  // is Kn delta for either sign of delta.
  const double d0 = 2e-6;
  auto p = make_pair(d0, PairStiffness::BondOnly);
  p.sim->step(1);
  EXPECT_NEAR(p.sim->force(p.b).x(), kKn * d0, 1e-9 * kKn * d0);
  pull(p, 0.01, 3000);  // 3 um apart: delta = -1 um, in tension
  const double dt = overlap(p);
  EXPECT_NEAR(dt, -1e-6, 1e-12);
  EXPECT_NEAR(p.sim->force(p.b).x(), kKn * dt, 1e-6 * kKn * d0);
  pull(p, -0.01, 6000);  // back and 3 um further: delta = +5 um
  const double dc = overlap(p);
  EXPECT_NEAR(p.sim->force(p.b).x(), kKn * dc, 1e-6 * kKn * d0);
  EXPECT_EQ(p.sim->intact_bonds(), 1u);

  // The same path with the contact in parallel (PC04) is stiffer in compression: Kn + kn-bar A against kn-bar A.
  auto q = make_pair(d0, PairStiffness::Parallel);
  pull(q, 0.01, 3000);
  const double ft = q.sim->force(q.b).x();
  pull(q, -0.01, 6000);
  const double fc = q.sim->force(q.b).x();
  const double kbar = 10.9e9 / (2 * kR) * kA;
  EXPECT_NEAR(ft, -kbar * 3e-6, 1e-6 * kbar * 3e-6);
  EXPECT_NEAR(fc, kKn * 5e-6 + kbar * 3e-6, 1e-6 * kKn * 5e-6);
}

TEST(BondOnly, TensileBreakAtTheClosedFormAndTheContactClosesAtTheBondsRest) {
  // Bonded across a gap of 1 um: zero force at bonding; it breaks at delta - delta0 = -sigma_c A / Kn.
  const double d0 = -1e-6, v = 0.01;
  auto p = make_pair(d0, PairStiffness::BondOnly);
  const double un = kSigma * kA / kKn;
  std::int64_t n = 0;
  p.sim->set_velocity(p.b, Vec3(v, 0, 0));
  while (p.sim->break_events().empty() && n < 100000) {
    p.sim->step(1);
    ++n;
  }
  ASSERT_EQ(p.sim->break_events().size(), 1u);
  const auto& ev = p.sim->break_events().front();
  EXPECT_EQ(ev.mode, BreakMode::Tensile);
  EXPECT_NEAR(static_cast<double>(ev.step), std::ceil(un / (v * kDt)), 1.0);
  EXPECT_NEAR(ev.normal_force, -kSigma * kA, kKn * v * kDt * 1.01);
  EXPECT_EQ(p.sim->force(p.b).norm(), 0.0);  // a tensile break leaves the contact open
  // Pressed back: still no force until the bond's rest overlap delta0 (before the spheres touch), then Kn.
  const double back = overlap(p) - d0;  // < 0
  pull(p, -v, static_cast<std::int64_t>(std::floor(-back / (v * kDt))) - 2);
  EXPECT_LT(overlap(p), d0);
  EXPECT_EQ(p.sim->force(p.b).norm(), 0.0);
  pull(p, -v, 1002);  // 1 um past delta0: the spheres now just touch
  EXPECT_NEAR(overlap(p), 0.0, 2 * v * kDt);
  EXPECT_NEAR(p.sim->force(p.b).x(), kKn * (overlap(p) - d0), 1e-6 * kKn * 1e-6);
}

TEST(BondOnly, ShearBreakHandsTheBondsForceToTheContactWithoutAJump) {
  // Pressed to Fn = 3 tau_c A (so that mu Fn = 1.5 tau_c A exceeds the shear force at the break), then sheared
  // until the bond fails in shear. The force on b is continuous through the break: the step of the break
  // differs from the step before by one increment, as every other step does. (From the next step on the
  // contact's shear dashpot adds its viscous force, which the bond does not have.)
  const double d0 = 1e-6, v = 0.01;
  auto p = make_pair(d0, PairStiffness::BondOnly);
  const double fn_target = 3 * kTau * kA;
  pull(p, -v, static_cast<std::int64_t>(std::round((fn_target / kKn - d0) / (v * kDt))));
  EXPECT_NEAR(p.sim->force(p.b).x(), fn_target, kKn * v * kDt * 1.01);
  p.sim->set_velocity(p.b, Vec3(0, v, 0));
  Vec3 before = p.sim->force(p.b);
  double largest_step = 0.0, at_break = -1.0;
  for (int s = 0; s < 100000 && at_break < 0.0; ++s) {
    p.sim->step(1);
    const Vec3 f = p.sim->force(p.b);
    const double jump = (f - before).norm();
    if (!p.sim->break_events().empty()) at_break = jump;
    else largest_step = std::max(largest_step, jump);
    before = f;
  }
  ASSERT_EQ(p.sim->break_events().size(), 1u);
  const auto& ev = p.sim->break_events().front();
  EXPECT_EQ(ev.mode, BreakMode::Shear);
  EXPECT_NEAR(ev.shear_force.norm(), kTau * kA, 1e-3 * kTau * kA);
  EXPECT_GT(largest_step, 0.0);
  EXPECT_LE(at_break, 1.5 * largest_step) << "the force jumps at the break";
  // The contact now carries it: the normal force as before, the shear force growing with Ks until it slides
  // at mu Fn (read in the pair's frame, which the shear has tilted).
  p.sim->step(20000);
  const Vec3 f = p.sim->force(p.b);
  const Vec3 n = (p.sim->position(p.b) - p.sim->position(p.a)).normalized();
  const double fn = f.dot(n), fs = (f - fn * n).norm();
  EXPECT_NEAR(fn, fn_target, 0.03 * fn_target);
  EXPECT_NEAR(fs, 0.5 * fn, 1e-4 * fn);
}

TEST(BondOnly, TheContactHoldsTheBondsSpringEnergyAfterTheHandover) {
  // Across a shear break the pair's strain energy moves from the bond to the contact (one step's increment
  // apart), and only what the contact does not hold counts as released (EnergyBalance::bond_released).
  const double d0 = 1e-6, v = 0.01;
  auto p = make_pair(d0, PairStiffness::BondOnly);
  pull(p, -v, static_cast<std::int64_t>(std::round((3 * kTau * kA / kKn - d0) / (v * kDt))));
  p.sim->set_velocity(p.b, Vec3(0, v, 0));
  double before = 0.0;
  while (p.sim->break_events().empty()) {
    before = p.sim->energy().bond_strain;
    p.sim->step(1);
  }
  const auto e = p.sim->energy();
  EXPECT_EQ(e.bond_strain, 0.0);
  // The contact holds the bond's spring energy (one step's increment apart); what is released is the rest.
  EXPECT_NEAR(e.contact_strain, before, 1e-3 * before);
  EXPECT_NEAR(e.bond_released, p.sim->break_events().front().strain_energy - e.contact_strain, 1e-9 * before);
}

TEST(BondOnly, RefusedWithHertzMindlinAndWithoutTheFusedPass) {
  Specimen s;
  s.id = {1, 2};
  s.position = {Vec3::Zero(), Vec3(2 * kR, 0, 0)};
  s.radius = {kR, kR};
  s.bonds = {{1, 2, kSigma, kTau}};
  SimulationParams p;
  p.bond.pair_stiffness = PairStiffness::BondOnly;
  p.contact.law = "hertz_mindlin";
  EXPECT_THROW(Simulation(s, p), std::invalid_argument);
  p.contact.law = "linear";
  p.integration.fused_bonds = false;
  EXPECT_THROW(Simulation(s, p), std::invalid_argument);
}

// ---- moment weight ----------------------------------------------------------------------------------

struct Bent {
  std::int64_t step = -1;
  BreakMode mode = BreakMode::Tensile;
};

// Opposite spins w about z (bending) or about x (twist) on a bond across a 1 um gap, with moment weight beta.
Bent bend(double beta, bool twist, std::int64_t max_steps) {
  Specimen s;
  s.id = {10, 20};
  s.position = {Vec3::Zero(), Vec3(2 * kR + 1e-6, 0, 0)};
  s.radius = {kR, kR};
  s.bonds = {{10, 20, kSigma, kTau}};
  SimulationParams p;
  p.integration.dt = kDt;
  p.bond.stiffness_ratio = 2.5;
  p.bond.moment_weight = beta;
  Simulation sim(s, p);
  const std::size_t a = sim.index_of(10), b = sim.index_of(20);
  sim.set_fixed(a, true);
  sim.set_fixed(b, true);
  const Vec3 axis = twist ? Vec3::UnitX() : Vec3::UnitZ();
  const double w = twist ? 5.0 : 0.5;
  sim.set_angular_velocity(a, -w * axis);
  sim.set_angular_velocity(b, w * axis);
  while (sim.step_count() < max_steps && sim.break_events().empty()) sim.step(1);
  Bent out;
  if (!sim.break_events().empty()) {
    out.step = sim.break_events().front().step;
    out.mode = sim.break_events().front().mode;
  }
  return out;
}

TEST(MomentWeight, BendingBreaksAtTheClosedFormAngleOverBeta) {
  // sigma_max = beta kn-bar R theta (eq. 8): theta = sigma_c / (beta kn-bar R), relative rotation 2 w dt per step.
  const double kn = 150e9 / (2 * kR);
  const double theta1 = kSigma / (kn * kR);
  for (const double beta : {1.0, 0.5, 0.25}) {
    const auto r = bend(beta, false, 200000);
    ASSERT_GT(r.step, 0) << beta;
    EXPECT_NEAR(static_cast<double>(r.step), std::ceil(theta1 / beta / (2 * 0.5 * kDt)), 1.0) << beta;
    EXPECT_EQ(r.mode, BreakMode::Tensile);
  }
  // beta = 0: the moment is carried but never breaks the bond (4 x the beta = 1 angle).
  EXPECT_EQ(bend(0.0, false, static_cast<std::int64_t>(4 * theta1 / kDt)).step, -1);
}

TEST(MomentWeight, TwistBreaksAtTheClosedFormAngleOverBeta) {
  // tau_max = beta ks-bar R theta: theta = tau_c / (beta ks-bar R), ks-bar = kn-bar / 2.5.
  const double ks = 150e9 / (2 * kR) / 2.5;
  const double theta1 = kTau / (ks * kR);
  for (const double beta : {1.0, 0.5}) {
    const auto r = bend(beta, true, 400000);
    ASSERT_GT(r.step, 0) << beta;
    EXPECT_NEAR(static_cast<double>(r.step), std::ceil(theta1 / beta / (2 * 5.0 * kDt)), 1.0) << beta;
    EXPECT_EQ(r.mode, BreakMode::Shear);
  }
  EXPECT_EQ(bend(0.0, true, static_cast<std::int64_t>(3 * theta1 / (10.0 * kDt))).step, -1);
}

// ---- platen stiffness -----------------------------------------------------------------------------

TEST(WallStiffness, TheWallsOwnKnOrTheSpheres) {
  for (const double kw : {0.0, 3.0e8}) {
    Specimen s;
    s.id = {1};
    s.position = {Vec3(0, 0, kR - 1e-6)};  // 1 um into the wall z = 0
    s.radius = {kR};
    SimulationParams p;
    p.integration.dt = kDt;
    p.contact.wall_stiffness = kw;
    Simulation sim(s, p);
    sim.set_fixed(0, true);
    sim.add_wall(Vec3::Zero(), Vec3::UnitZ());
    sim.step(1);
    const double expected = (kw > 0.0 ? kw : M_PI * 2 * kR * p.contact.youngs_modulus / 4) * 1e-6;
    EXPECT_NEAR(sim.force(0).z(), expected, 1e-9 * expected) << kw;
  }
}

// ---- rotational local damping ------------------------------------------------------------------------

// Sphere b free, bonded to a fixed sphere a, set spinning about the bond axis: a torsional oscillator. Returns
// the successive peaks of |w_x| (one per half period).
std::vector<double> twist_peaks(bool rotational_damping, double alpha, double* closure) {
  Specimen s;
  s.id = {10, 20};
  s.position = {Vec3::Zero(), Vec3(2 * kR + 1e-6, 0, 0)};
  s.radius = {kR, kR};
  s.bonds = {{10, 20, 1e12, 1e12}};  // unbreakable here
  SimulationParams p;
  p.integration.safety = 0.05;
  p.integration.local_damping = alpha;
  p.integration.rotational_damping = rotational_damping;
  Simulation sim(s, p);
  const std::size_t a = sim.index_of(10), b = sim.index_of(20);
  sim.set_fixed(a, true);
  sim.set_angular_velocity(b, Vec3(100.0, 0, 0));
  std::vector<double> peaks;
  double prev2 = 0, prev1 = std::abs(sim.angular_velocity(b).x());
  peaks.push_back(prev1);
  for (int s2 = 0; s2 < 20000 && peaks.size() < 7; ++s2) {
    sim.step(1);
    const double w = std::abs(sim.angular_velocity(b).x());
    if (prev1 > prev2 && prev1 >= w && s2 > 1) peaks.push_back(prev1);
    prev2 = prev1;
    prev1 = w;
  }
  if (closure) {  // the spin was set after construction: the input is its kinetic energy
    const auto e = sim.energy();
    const double input = 0.5 * sim.inertia(b) * 100.0 * 100.0;
    *closure = (input - e.stored() - e.dissipated()) / input;
  }
  return peaks;
}

TEST(RotationalDamping, PeakSpinFallsByTheClosedFormRatioEveryHalfPeriod) {
  const double alpha = 0.3;
  double closure = 1.0;
  const auto peaks = twist_peaks(true, alpha, &closure);
  ASSERT_GE(peaks.size(), 5u);
  const double expected = std::sqrt((1 - alpha) / (1 + alpha));  // theory.md eq. 10
  for (std::size_t k = 1; k + 1 < peaks.size(); ++k)
    EXPECT_NEAR(peaks[k + 1] / peaks[k], expected, 0.03 * expected) << k;
  // The work of the damping torque is counted (EnergyBalance::local_damping holds most of the input); the
  // midpoint-velocity work is first order in dt, as for the forces (EngineEnergy tests: 5e-3).
  EXPECT_LT(std::abs(closure), 5e-3);
  // Off: the spin is not damped (the bond has no dashpot), the peaks stay.
  const auto free = twist_peaks(false, alpha, nullptr);
  ASSERT_GE(free.size(), 5u);
  for (std::size_t k = 1; k + 1 < free.size(); ++k) EXPECT_NEAR(free[k + 1] / free[k], 1.0, 0.01) << k;
}

}  // namespace
}  // namespace rockdem
