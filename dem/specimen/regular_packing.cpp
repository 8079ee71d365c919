#include "specimen/regular_packing.h"

#include "specimen/bonding.h"

#include <fmt/core.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace rockdem {

std::string lattice_name(Lattice lattice) {
  switch (lattice) {
    case Lattice::SimpleCubic: return "simple_cubic";
    case Lattice::FaceCentredCubic: return "fcc";
    case Lattice::HexagonalClosePacked: return "hcp";
  }
  return "?";
}

Lattice lattice_from_name(const std::string& name) {
  for (Lattice l : {Lattice::SimpleCubic, Lattice::FaceCentredCubic, Lattice::HexagonalClosePacked})
    if (lattice_name(l) == name) return l;
  throw std::invalid_argument(fmt::format("unknown regular packing '{}'; available: simple_cubic, fcc, hcp", name));
}

Vec3 lattice_period(Lattice lattice, double r) {
  switch (lattice) {
    case Lattice::SimpleCubic: return Vec3::Constant(2.0 * r);
    case Lattice::FaceCentredCubic: return Vec3::Constant(2.0 * std::sqrt(2.0) * r);
    case Lattice::HexagonalClosePacked: return Vec3(2.0 * r, 2.0 * std::sqrt(3.0) * r, 4.0 * std::sqrt(2.0 / 3.0) * r);
  }
  return Vec3::Zero();
}

namespace {

// Site (i, j, k) of the lattice relative to the first site, or false if (i, j, k) is not a site.
bool site(Lattice lattice, double r, long i, long j, long k, Vec3& x) {
  switch (lattice) {
    case Lattice::SimpleCubic:
      x = 2.0 * r * Vec3(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
      return true;
    case Lattice::FaceCentredCubic: {
      // Half-cell steps a/2 = sqrt 2 R; FCC sites have an even coordinate sum.
      if ((i + j + k) % 2 != 0) return false;
      x = std::sqrt(2.0) * r * Vec3(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
      return true;
    }
    case Lattice::HexagonalClosePacked: {
      // Triangular layer: rows along x (spacing 2R), rows sqrt 3 R apart, odd rows shifted by R;
      // layer B shifted by (R, R / sqrt 3); layers 2 sqrt(2/3) R apart.
      const double b = (k % 2 != 0) ? 1.0 : 0.0;
      x = Vec3(r * (2.0 * static_cast<double>(i) + static_cast<double>(j % 2) + b),
               r * (std::sqrt(3.0) * static_cast<double>(j) + b / std::sqrt(3.0)),
               r * 2.0 * std::sqrt(2.0 / 3.0) * static_cast<double>(k));
      return true;
    }
  }
  return false;
}

std::string params_toml(const RegularPackingParams& p) {
  return fmt::format(
      "[specimen]\npacking = \"{}\"\nradius = {:.17g}\nbox_lo = [{:.17g}, {:.17g}, {:.17g}]\n"
      "box_hi = [{:.17g}, {:.17g}, {:.17g}]\nrelative_gap_tolerance = {:.17g}\nbond = {}\nseed = {}\n",
      lattice_name(p.lattice), p.radius, p.box.lo.x(), p.box.lo.y(), p.box.lo.z(), p.box.hi.x(), p.box.hi.y(),
      p.box.hi.z(), p.relative_gap_tolerance, p.bond ? "true" : "false", p.seed) +
         (p.bond ? p.strengths.to_toml() : std::string());
}

}  // namespace

Specimen regular_packing(const RegularPackingParams& p) {
  const double r = p.radius;
  const Vec3 size = p.box.size();
  if (!(r > 0.0) || !(size.minCoeff() >= 2.0 * r))
    throw std::invalid_argument(fmt::format("regular packing: radius {} m does not fit a box of {} x {} x {} m", r,
                                            size.x(), size.y(), size.z()));
  // Sites whose centres lie in [lo + R, hi - R] with the first site at lo + R, then the block is centred.
  const Vec3 room = size - Vec3::Constant(2.0 * r);
  const double slack = 1e-12 * size.maxCoeff();
  const double step = r;  // no lattice has an index step shorter than R along an axis
  const long ni = static_cast<long>(room.x() / step) + 2;
  const long nj = static_cast<long>(room.y() / step) + 2;
  const long nk = static_cast<long>(room.z() / step) + 2;
  Specimen s;
  Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 max = -min;
  for (long k = 0; k < nk; ++k)
    for (long j = 0; j < nj; ++j)
      for (long i = 0; i < ni; ++i) {
        Vec3 x;
        if (!site(p.lattice, r, i, j, k, x)) continue;
        if ((x.array() > room.array() + slack).any()) continue;
        s.position.push_back(x);
        min = min.cwiseMin(x);
        max = max.cwiseMax(x);
      }
  const Vec3 shift = p.box.lo + Vec3::Constant(r) + 0.5 * (room - (max - min)) - min;
  for (Vec3& x : s.position) x += shift;
  s.radius.assign(s.position.size(), r);
  s.id.resize(s.position.size());
  for (std::size_t n = 0; n < s.id.size(); ++n) s.id[n] = static_cast<std::uint32_t>(n);
  s.box = p.box;
  if (p.bond) bond_near_pairs(s, p.relative_gap_tolerance * r, p.strengths, p.seed);
  s.provenance = {lattice_name(p.lattice), p.seed, params_toml(p), code_version(), ""};
  return s;
}

}  // namespace rockdem
