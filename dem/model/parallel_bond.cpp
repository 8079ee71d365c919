// Parallel bond (Potyondy & Cundall 2004, "PC04" below; formulas as in ../shared/VALIDATION_NOTES.md).
#include "model/parallel_bond.h"

#include <algorithm>
#include <cmath>

#include "model/contact_kernel.h"

namespace rockdem {
namespace {

class ParallelBond final : public BondLaw {
 public:
  explicit ParallelBond(const BondParams& p) : params_(p) {}
  std::string name() const override { return "parallel_bond"; }

  void setup(const ParticleStore& p, BondStore& b, std::size_t k) const override {
    const double ra = p.r[b.a[k]], rb = p.r[b.b[k]];
    const double R = params_.radius_multiplier * std::min(ra, rb);  // PC04 eq. 8: R-bar = lambda min(RA, RB)
    b.radius[k] = R;
    b.area[k] = M_PI * R * R;                    // A = pi R^2
    b.inertia[k] = 0.25 * M_PI * R * R * R * R;  // I = pi R^4 / 4
    b.polar[k] = 0.5 * M_PI * R * R * R * R;     // J = pi R^4 / 2
    b.kn[k] = params_.youngs_modulus / (ra + rb);  // kn-bar = E-bar / (RA + RB)  (PC04 eq. 20)
    b.ks[k] = b.kn[k] / params_.stiffness_ratio;   // ks-bar = kn-bar / kappa-bar
  }

  std::size_t compute(const ParticleStore& p, BondStore& b, std::size_t begin, std::size_t end,
                      const BondStepInfo& info) const override {
    return info.rotation ? loop<true>(p, b, begin, end, info.dt) : loop<false>(p, b, begin, end, info.dt);
  }

  BondStiffness stiffness(const BondStore& b, std::size_t k) const override {
    return {b.kn[k] * b.area[k], b.ks[k] * b.area[k], b.kn[k] * b.inertia[k], b.ks[k] * b.polar[k]};
  }

  // Elastic energy of the four springs: F^2 / (2 k) for each force and moment component.
  double strain_energy(const BondStore& b, std::size_t k) const override {
    const double kna = b.kn[k] * b.area[k], ksa = b.ks[k] * b.area[k];
    return 0.5 * (b.fn[k] * b.fn[k] / kna + b.fs[k].squaredNorm() / ksa + b.mn[k] * b.mn[k] / (b.ks[k] * b.polar[k]) +
                  b.ms[k].squaredNorm() / (b.kn[k] * b.inertia[k]));
  }
  // seed 000 eq. 1: sigma_max = -Fn / A + |Ms| R / I (tension positive).
  double sigma_max(const BondStore& b, std::size_t k) const override {
    return -b.fn[k] / b.area[k] + b.ms[k].norm() * b.radius[k] / b.inertia[k];
  }
  // seed 000 eq. 2: tau_max = |Fs| / A + |Mn| R / J.
  double tau_max(const BondStore& b, std::size_t k) const override {
    return b.fs[k].norm() / b.area[k] + std::abs(b.mn[k]) * b.radius[k] / b.polar[k];
  }

 private:
  template <bool Rot>
  std::size_t loop(const ParticleStore& p, BondStore& b, std::size_t begin, std::size_t end, double dt) const {
    std::size_t failed = 0;
    for (std::size_t k = begin; k < end; ++k) {
      if (b.broken[k] != kIntact) continue;
      const std::uint32_t ia = b.a[k], ib = b.b[k];
      const Vec3 d = p.x[ib] - p.x[ia];
      const double dist = d.norm();
      const Vec3 n = d / dist;
      // Bond centre in the middle of the gap between the two surfaces.
      const Vec3 arm_a = (p.r[ia] + 0.5 * (dist - p.r[ia] - p.r[ib])) * n;
      const Vec3 arm_b = arm_a - d;
      Vec3 vrel = p.v[ib] - p.v[ia];
      double phi = 0.0;
      if constexpr (Rot) {
        vrel += p.w[ib].cross(arm_b) - p.w[ia].cross(arm_a);
        phi = 0.5 * (p.w[ia] + p.w[ib]).dot(n) * dt;
      }
      const double vn = vrel.dot(n);
      const Vec3 vt = vrel - vn * n;
      const double A = b.area[k];
      // PC04 eq. 11-12: dFn = kn A dUn (dUn: overlap increment), dFs = -ks A dUs; the shear force is
      // first rotated with the bond's frame.
      b.fn[k] -= b.kn[k] * A * vn * dt;
      kernel::rotate_tangential(b.fs[k], n, phi);
      b.fs[k] -= b.ks[k] * A * dt * vt;
      double sigma = -b.fn[k] / A;
      double tau = b.fs[k].norm() / A;
      if constexpr (Rot) {
        // PC04 eq. 13: dMn = -ks J dtheta_n (twist), dMs = -kn I dtheta_s (bending); bending moment
        // rotated with the frame like the shear force.
        const Vec3 dth = (p.w[ib] - p.w[ia]) * dt;
        const double dthn = dth.dot(n);
        kernel::rotate_tangential(b.ms[k], n, phi);
        b.mn[k] -= b.ks[k] * b.polar[k] * dthn;
        b.ms[k] -= b.kn[k] * b.inertia[k] * (dth - dthn * n);
        sigma += b.ms[k].norm() * b.radius[k] / b.inertia[k];   // seed 000 eq. 1
        tau += std::abs(b.mn[k]) * b.radius[k] / b.polar[k];    // seed 000 eq. 2
      }
      if (sigma >= b.sigma_c[k] || tau >= b.tau_c[k]) {
        b.broken[k] = kNewlyBroken;
        b.f[k].setZero();
        b.ta[k].setZero();
        b.tb[k].setZero();
        ++failed;
        continue;
      }
      const Vec3 fb = b.fn[k] * n + b.fs[k];  // force on b
      b.f[k] = -fb;
      if constexpr (Rot) {
        const Vec3 mb = b.mn[k] * n + b.ms[k];  // moment on b
        b.ta[k] = arm_a.cross(-fb) - mb;
        b.tb[k] = arm_b.cross(fb) + mb;
      }
    }
    return failed;
  }

  BondParams params_;
};

}  // namespace

std::unique_ptr<BondLaw> make_parallel_bond(const BondParams& params) {
  return std::make_unique<ParallelBond>(params);
}

}  // namespace rockdem
