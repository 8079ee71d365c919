// The linear contact law against closed forms: restitution of the spring-dashpot, e = exp(-zeta pi /
// sqrt(1 - zeta^2)) with the contact lasting pi / omega_d; the Mohr-Coulomb slip threshold and the work
// of friction; and the model registry.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/simulation.h"
#include "model/contact_law.h"

namespace rockdem {
namespace {

constexpr double kR = 3.5e-3;

struct Collision {
  double restitution, duration;
};

// Two equal spheres approach head-on at 1 m/s each; no friction, no rotation.
Collision collide(const ContactParams& c) {
  Specimen s;
  s.id = {0, 1};
  s.position = {Vec3::Zero(), Vec3(2 * kR + 1e-6, 0, 0)};
  s.radius = {kR, kR};
  SimulationParams p;
  p.contact = c;
  p.contact.friction = 0.0;
  p.integration.rotation = false;
  // A step of 1 % of the undamped critical one (the engine's critical step includes the dashpot factor).
  p.integration.safety = 0.01 / damping_stability_factor(c.zeta());
  Simulation sim(s, p);
  sim.set_velocity(0, Vec3(1, 0, 0));
  sim.set_velocity(1, Vec3(-1, 0, 0));
  double t_in = -1, t_out = -1;
  while (sim.step_count() < 100000) {
    sim.step(1);
    const bool touching = sim.touching_contacts() > 0;
    if (touching && t_in < 0) t_in = sim.time();
    if (!touching && t_in >= 0) {
      t_out = sim.time();
      break;
    }
  }
  const double v_out = sim.velocity(1).x() - sim.velocity(0).x();
  return {v_out / 2.0, t_out - t_in};
}

// Contact detection is at whole steps (160 to 270 per contact here) and the dashpot acts on half-step
// velocities: an O(omega dt) error, about 1e-3 of the incoming velocity (8e-4 seen for e = 0.015).
TEST(LinearContact, RestitutionMatchesDampedOscillator) {
  for (const double e : {0.9, 0.5, 0.015}) {
    ContactParams c;
    c.restitution = e;
    const double zeta = -std::log(e) / std::sqrt(M_PI * M_PI + std::log(e) * std::log(e));
    EXPECT_NEAR(c.zeta(), zeta, 1e-15);
    const double e_closed = std::exp(-zeta * M_PI / std::sqrt(1 - zeta * zeta));  // = e
    const auto r = collide(c);
    EXPECT_NEAR(r.restitution, e_closed, 1.5e-3) << "e = " << e;
    // Duration pi / omega_d, omega_d = sqrt(Kn / m*) sqrt(1 - zeta^2), Kn = pi D E / 4 (seed 001).
    const double m = 2630 * 4.0 / 3.0 * M_PI * kR * kR * kR;
    const double kn = M_PI * 2 * kR * 150e9 / 4;
    const double td = M_PI / (std::sqrt(kn / (0.5 * m)) * std::sqrt(1 - zeta * zeta));
    EXPECT_NEAR(r.duration, td, 0.01 * td) << "e = " << e;
  }
}

// A sphere held at overlap delta on a wall and dragged along it: the shear force grows as Ks s until
// it reaches mu Kn delta and stays there (Kn = pi D E / 4 with D the ball's diameter, Ks = 0.2 Kn);
// the friction work is mu Kn delta times the distance slid. mu is the contact law's, or the wall's own
// (Simulation::set_wall_friction) when wall_mu >= 0.
void check_slip_threshold(double law_mu, double wall_mu) {
  const double delta = 1e-6, v = 0.01, dt = 1e-7;
  Specimen s;
  s.id = {3};
  s.position = {Vec3(0, 0, kR - delta)};
  s.radius = {kR};
  SimulationParams p;
  p.contact.damping_ratio = 0.0;
  p.contact.friction = law_mu;
  p.integration.dt = dt;
  Simulation sim(s, p);
  sim.add_wall(Vec3::Zero(), Vec3::UnitZ());
  if (wall_mu >= 0.0) sim.set_wall_friction(0, wall_mu);
  const double mu = wall_mu >= 0.0 ? wall_mu : law_mu;
  sim.set_fixed(0, true);
  sim.set_velocity(0, Vec3(v, 0, 0));
  const double kn = M_PI * 2 * kR * 150e9 / 4, ks = 0.2 * kn;
  const double limit = mu * kn * delta;
  const double s_slip = limit / ks;
  // Drag to three times the slip distance (or 100 steps on a frictionless wall).
  const int steps = mu > 0.0 ? static_cast<int>(3 * s_slip / (v * dt)) : 100;
  for (int k = 1; k <= steps; ++k) {
    sim.step(1);
    const double expected = std::min(ks * v * dt * k, limit);
    ASSERT_NEAR(sim.wall_force(0).x(), expected, 1e-9 * kn * delta) << "step " << k;
    ASSERT_NEAR(sim.wall_normal_force(0), kn * delta, 1e-9 * kn * delta);
  }
  const double slid = v * dt * steps - s_slip;
  EXPECT_NEAR(sim.energy().friction, limit * slid, 1e-3 * limit * slid + 1e-30);
}

TEST(LinearContact, FrictionSlipThreshold) { check_slip_threshold(0.5, -1.0); }

// A platen with its own friction: lower than the particles', zero (frictionless platen: no shear force at
// all), and friction on a wall while the particles are frictionless (the kernel's shear path is chosen
// from the walls' coefficients, not only the law's).
TEST(LinearContact, WallFrictionOverridesTheLaw) {
  check_slip_threshold(0.5, 0.2);
  check_slip_threshold(0.5, 0.0);
  check_slip_threshold(0.0, 0.3);
}

TEST(ContactRegistry, UnknownLawListsTheAvailableOnes) {
  ContactParams c;
  c.law = "hertz";
  try {
    make_contact_law(c);
    FAIL() << "unknown law accepted";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'hertz'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("linear"), std::string::npos) << msg;
    EXPECT_NE(msg.find("hertz_mindlin"), std::string::npos) << msg;
  }
  for (const auto& name : contact_law_names()) {
    c.law = name;
    EXPECT_EQ(make_contact_law(c)->name(), name);
  }
}

// Hertz: Fn = 4/3 E* sqrt(R*) delta^(3/2) between two equal spheres, E* = E / (2 (1 - nu^2)).
TEST(HertzMindlinContact, NormalForceMatchesHertz) {
  const double delta = 2e-6;
  Specimen s;
  s.id = {0, 1};
  s.position = {Vec3::Zero(), Vec3(2 * kR - delta, 0, 0)};
  s.radius = {kR, kR};
  SimulationParams p;
  p.contact.law = "hertz_mindlin";
  p.contact.poisson_ratio = 0.25;
  Simulation sim(s, p);
  const double e_star = 150e9 / (2 * (1 - 0.25 * 0.25));
  const double fn = 4.0 / 3.0 * e_star * std::sqrt(kR / 2) * std::pow(delta, 1.5);
  EXPECT_NEAR(sim.force(1).x(), fn, 1e-9 * fn);
  EXPECT_NEAR(sim.force(0).x(), -fn, 1e-9 * fn);
}

}  // namespace
}  // namespace rockdem
