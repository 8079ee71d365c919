#include "measure/failure_plane.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

namespace rockdem::measure {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
constexpr int kBinsPerHalfThickness = 4;                // bin width h/4 in the grid scan
constexpr int kWindowBins = 2 * kBinsPerHalfThickness;  // window 2h
constexpr int kRefinePasses = 4;

// Normal with n.z() >= 0; a horizontal normal (n.z() == 0) points into x > 0 (y > 0 when x == 0).
Vec3 canonical(Vec3 n) {
  n.normalize();
  if (n.z() < 0 || (n.z() == 0 && (n.x() < 0 || (n.x() == 0 && n.y() < 0)))) n = -n;
  return n;
}

// The search grid: D normals of a Fibonacci lattice on the upper hemisphere, with the bin layout of each normal
// over a fixed box (the same for the observed cloud and every null cloud, so that their statistics compare).
struct Grid {
  std::vector<float> nx, ny, nz, t0;  // t0: start of the first bin (coordinates relative to the box's lower corner)
  std::vector<int> bins;
  float inv_w = 0;
  int max_bins = 0;
};

Grid make_grid(std::size_t d, const Box& range, double h) {
  Grid g;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  const double w = h / kBinsPerHalfThickness;
  g.inv_w = static_cast<float>(1.0 / w);
  const Vec3 L = range.size();
  for (std::size_t i = 0; i < d; ++i) {
    const double z = (static_cast<double>(i) + 0.5) / static_cast<double>(d);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * static_cast<double>(i);
    const Vec3 n(r * std::cos(phi), r * std::sin(phi), z);
    // Projection range of the box [0, L] on n, with one bin of margin each side for rounding.
    double lo = 0, hi = 0;
    for (int a = 0; a < 3; ++a) (n(a) < 0 ? lo : hi) += n(a) * L(a);
    g.nx.push_back(static_cast<float>(n.x()));
    g.ny.push_back(static_cast<float>(n.y()));
    g.nz.push_back(static_cast<float>(n.z()));
    g.t0.push_back(static_cast<float>(lo - w));
    const int nb = static_cast<int>(std::ceil((hi - lo) / w)) + 3;
    g.bins.push_back(std::max(nb, kWindowBins));
    g.max_bins = std::max(g.max_bins, g.bins.back());
  }
  return g;
}

// Points as a structure of arrays, relative to the grid box's lower corner (float for the scan; the refinement
// uses the double coordinates).
struct Cloud {
  std::vector<Vec3> p;  // absolute, double
  std::vector<float> x, y, z;
  std::vector<int> bin;  // scratch for the scan
  void set(const Vec3& origin) {
    x.resize(p.size());
    y.resize(p.size());
    z.resize(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      x[i] = static_cast<float>(p[i].x() - origin.x());
      y[i] = static_cast<float>(p[i].y() - origin.y());
      z[i] = static_cast<float>(p[i].z() - origin.z());
    }
  }
};

struct Slab {
  Vec3 n = Vec3::UnitZ();
  double lo = 0;  // inliers: lo <= n·x <= lo + 2h
  std::size_t count = 0;
};

// Step 1: the normal and bin-aligned window with the most points.
Slab scan(Cloud& c, const Grid& g, const Vec3& origin, double h, std::vector<std::uint32_t>& hist) {
  hist.resize(static_cast<std::size_t>(g.max_bins));
  const std::size_t n = c.x.size();
  const float* xs = c.x.data();
  const float* ys = c.y.data();
  const float* zs = c.z.data();
  std::vector<int>& idx = c.bin;
  idx.resize(n);
  int* bin = idx.data();
  std::size_t best = 0, best_d = 0;
  int best_b = 0;
  for (std::size_t d = 0; d < g.nx.size(); ++d) {
    const float ax = g.nx[d], ay = g.ny[d], az = g.nz[d], t0 = g.t0[d], iw = g.inv_w;
    const int nb = g.bins[d];
    std::uint32_t* hs = hist.data();
    std::fill(hs, hs + nb, 0u);
    // Bin indices first (a loop the compiler vectorises), then the histogram.
    for (std::size_t i = 0; i < n; ++i)
      bin[i] = std::clamp(static_cast<int>((ax * xs[i] + ay * ys[i] + az * zs[i] - t0) * iw), 0, nb - 1);
    for (std::size_t i = 0; i < n; ++i) ++hs[bin[i]];
    std::size_t s = 0;
    for (int b = 0; b < kWindowBins; ++b) s += hs[b];
    if (s > best) { best = s; best_d = d; best_b = 0; }
    for (int b = kWindowBins; b < nb; ++b) {
      s += hs[b];
      s -= hs[b - kWindowBins];
      if (s > best) { best = s; best_d = d; best_b = b - kWindowBins + 1; }
    }
  }
  Slab sl;
  sl.n = Vec3(g.nx[best_d], g.ny[best_d], g.nz[best_d]).normalized();
  const double w = h / kBinsPerHalfThickness;
  sl.lo = static_cast<double>(g.t0[best_d]) + best_b * w + sl.n.dot(origin);
  sl.count = best;
  return sl;
}

// The exact best window of width 2h along n among the points whose projection is within 3h of `guess`.
Slab exact_window(std::span<const Vec3> p, const Vec3& n, double guess, double h, std::vector<double>& q) {
  q.clear();
  for (const auto& x : p) {
    const double t = n.dot(x);
    if (std::abs(t - guess) <= 3 * h) q.push_back(t);
  }
  std::sort(q.begin(), q.end());
  Slab s;
  s.n = n;
  s.lo = guess - h;
  std::size_t j = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (j < i) j = i;
    while (j < q.size() && q[j] <= q[i] + 2 * h) ++j;
    if (j - i > s.count) { s.count = j - i; s.lo = q[i]; }
  }
  return s;
}

bool inside(const Slab& s, const Vec3& x, double h) {
  const double t = s.n.dot(x);
  return t >= s.lo && t <= s.lo + 2 * h;
}

// Step 2: exact window along the scanned normal, then least-squares planes through the inliers while the count
// does not drop.
Slab refine(std::span<const Vec3> p, Slab s, double h, std::vector<double>& q) {
  s = exact_window(p, s.n, s.lo + h, h, q);
  for (int pass = 0; pass < kRefinePasses && s.count >= 3; ++pass) {
    Vec3 c = Vec3::Zero();
    std::size_t k = 0;
    for (const auto& x : p)
      if (inside(s, x, h)) { c += x; ++k; }
    c /= static_cast<double>(k);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& x : p)
      if (inside(s, x, h)) { const Vec3 d = x - c; cov += d * d.transpose(); }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);  // eigenvalues ascending
    if (!(es.eigenvalues()(1) > 0)) break;
    const Vec3 n = canonical(es.eigenvectors().col(0));
    const Slab t = exact_window(p, n, n.dot(c), h, q);
    if (t.count < s.count) break;
    const bool same = t.count == s.count && (t.n - s.n).norm() < 1e-12;
    s = t;
    if (same) break;
  }
  return s;
}

Slab densest_slab(Cloud& c, const Grid& g, const Vec3& origin, double h, std::vector<std::uint32_t>& hist,
                  std::vector<double>& q) {
  c.set(origin);
  return refine(c.p, scan(c, g, origin, h, hist), h, q);
}

// Uniform double in [0, 1) from 53 random bits (portable, unlike std::uniform_real_distribution).
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

struct Excluded {
  Slab s;
  double h;
};

void uniform_cloud(std::mt19937_64& rng, const Box& box, std::size_t n, std::span<const Excluded> holes,
                   std::vector<Vec3>& out) {
  out.clear();
  const Vec3 L = box.size();
  std::size_t tries = 0;
  const std::size_t max_tries = 1000 * (n + 1);
  while (out.size() < n) {
    if (++tries > max_tries) throw std::runtime_error("find_failure_planes: the excluded bands fill the box");
    const double ux = unit(rng), uy = unit(rng), uz = unit(rng);
    const Vec3 x = box.lo + Vec3(ux * L.x(), uy * L.y(), uz * L.z());
    bool keep = true;
    for (const auto& e : holes) keep = keep && !inside(e.s, x, e.h);
    if (keep) out.push_back(x);
  }
}

// Volume of {x in [0, L] : a·x <= t} for a >= 0 componentwise (inclusion–exclusion over the box's vertices);
// components below a tiny threshold are treated as zero (the box is then a prism over the other axes).
double halfspace_volume(const Vec3& L, Vec3 a, double t) {
  std::array<double, 3> aa{}, ll{};
  double prism = 1, total = 0;
  int m = 0;
  for (int i = 0; i < 3; ++i) {
    if (a(i) <= 1e-9) { prism *= L(i); continue; }
    aa[static_cast<std::size_t>(m)] = a(i);
    ll[static_cast<std::size_t>(m)] = L(i);
    total += a(i) * L(i);
    ++m;
  }
  if (m == 0) return t >= 0 ? prism : 0.0;
  if (t <= 0) return 0.0;
  double full = prism;
  for (int i = 0; i < m; ++i) full *= ll[static_cast<std::size_t>(i)];
  if (t >= total) return full;
  // Use the smaller side for accuracy: V(t) = full − V(total − t) by the symmetry x → L − x.
  const bool mirror = t > 0.5 * total;
  const double tt = mirror ? total - t : t;
  double sum = 0, denom = 1;
  for (int i = 0; i < m; ++i) denom *= aa[static_cast<std::size_t>(i)] * (i + 1);
  for (int v = 0; v < (1 << m); ++v) {
    double shift = 0;
    int bits = 0;
    for (int i = 0; i < m; ++i)
      if (v & (1 << i)) { shift += aa[static_cast<std::size_t>(i)] * ll[static_cast<std::size_t>(i)]; ++bits; }
    const double r = std::max(0.0, tt - shift);
    sum += (bits % 2 ? -1.0 : 1.0) * std::pow(r, m);
  }
  const double vol = prism * sum / denom;
  return mirror ? full - vol : vol;
}

FailurePlane report(std::span<const Vec3> pts, std::span<const std::size_t> index, const Slab& s, const Box& box,
                    double h) {
  FailurePlane f;
  f.searched = true;
  f.normal = s.n;
  f.band_half_thickness = h;
  f.points = pts.size();
  Vec3 c = Vec3::Zero();
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (inside(s, pts[i], h)) { c += pts[i]; f.inlier_index.push_back(index[i]); }
  f.inliers = f.inlier_index.size();
  f.point = f.inliers ? Vec3(c / static_cast<double>(f.inliers)) : Vec3(s.n * (s.lo + h));
  f.inlier_share = pts.empty() ? 0.0 : static_cast<double>(f.inliers) / static_cast<double>(pts.size());
  f.angle_to_axis_deg = std::asin(std::min(1.0, std::abs(s.n.z()))) * kDeg;
  const double hor = std::hypot(s.n.x(), s.n.y());
  f.dip_direction_deg = hor > 1e-12 ? std::fmod(std::atan2(s.n.y(), s.n.x()) * kDeg + 360.0, 360.0)
                                    : std::numeric_limits<double>::quiet_NaN();
  const Vec3 L = box.size();
  f.expected_share = band_volume_in_box(box, s.n, s.lo + h, h) / (L.x() * L.y() * L.z());
  return f;
}

}  // namespace

double band_volume_in_box(const Box& box, const Vec3& n_in, double d, double h) {
  const Vec3 n = n_in.normalized();
  const Vec3 L = box.size();
  // In coordinates u = x − lo, flipped along the axes where n < 0 (u_i → L_i − u_i), all components are >= 0.
  double shift = n.dot(box.lo);
  Vec3 a = n;
  for (int i = 0; i < 3; ++i)
    if (a(i) < 0) { shift += a(i) * L(i); a(i) = -a(i); }
  const double hi = d + h - shift, lo = d - h - shift;
  return std::max(0.0, halfspace_volume(L, a, hi) - halfspace_volume(L, a, lo));
}

std::vector<FailurePlane> find_failure_planes(std::span<const Vec3> points, const Box& box,
                                              const FailurePlaneSettings& st) {
  const double h = st.band_half_thickness;
  if (!(h > 0) || !std::isfinite(h))
    throw std::invalid_argument("find_failure_planes: band half-thickness must be > 0");
  const Vec3 L = box.size();
  if (!(L.x() > 0 && L.y() > 0 && L.z() > 0)) throw std::invalid_argument("find_failure_planes: empty box");
  if (st.directions == 0) throw std::invalid_argument("find_failure_planes: no directions");
  std::vector<FailurePlane> out;
  if (points.size() < std::max<std::size_t>(st.min_points, 3)) return out;

  // The grid covers the box and any point outside it (breaks of a bulging specimen).
  Box range = box;
  for (const auto& x : points) {
    range.lo = range.lo.cwiseMin(x);
    range.hi = range.hi.cwiseMax(x);
  }
  const Grid g = make_grid(st.directions, range, h);
  std::vector<std::uint32_t> hist;
  std::vector<double> q;

  Cloud obs;
  obs.p.assign(points.begin(), points.end());
  std::vector<std::size_t> index(points.size());
  std::iota(index.begin(), index.end(), std::size_t{0});
  std::vector<Excluded> holes;
  Cloud null;

  for (int plane = 0; plane < std::max(1, std::min(st.max_planes, 2)); ++plane) {
    if (obs.p.size() < std::max<std::size_t>(st.min_points, 3)) break;
    const Slab s = densest_slab(obs, g, range.lo, h, hist, q);
    FailurePlane f = report(obs.p, index, s, box, h);

    std::mt19937_64 rng(st.seed ^ (0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(plane + 1)));
    std::vector<double> k_null;
    std::size_t at_least = 0;
    for (std::size_t m = 0; m < st.null_clouds; ++m) {
      uniform_cloud(rng, box, obs.p.size(), holes, null.p);
      const Slab ns = densest_slab(null, g, range.lo, h, hist, q);
      k_null.push_back(static_cast<double>(ns.count));
      at_least += ns.count >= s.count;
    }
    const double M = static_cast<double>(k_null.size());
    const double k = static_cast<double>(s.count);
    if (!k_null.empty()) {
      f.null_mean = std::accumulate(k_null.begin(), k_null.end(), 0.0) / M;
      double ss = 0;
      for (double v : k_null) ss += (v - f.null_mean) * (v - f.null_mean);
      f.null_sd = k_null.size() > 1 ? std::sqrt(ss / (M - 1)) : 0.0;
      f.z_score = f.null_sd > 0 ? (k - f.null_mean) / f.null_sd
                                : (k > f.null_mean ? std::numeric_limits<double>::infinity() : 0.0);
    }
    f.p_value = (1.0 + static_cast<double>(at_least)) / (1.0 + M);
    f.found = f.p_value <= st.p_max && f.z_score >= st.z_min;
    out.push_back(f);
    if (!f.found) break;

    // Remove the band's inliers for the next search; its null clouds leave the band empty too.
    holes.push_back({s, h});
    std::vector<Vec3> rest;
    std::vector<std::size_t> rest_index;
    for (std::size_t i = 0; i < obs.p.size(); ++i)
      if (!inside(s, obs.p[i], h)) { rest.push_back(obs.p[i]); rest_index.push_back(index[i]); }
    obs.p = std::move(rest);
    index = std::move(rest_index);
  }
  return out;
}

// --- The earlier single-plane fit. ---
namespace {

PlaneFit fit(std::span<const Vec3> pts, const std::vector<std::size_t>& use) {
  PlaneFit f;
  f.points_used = use.size();
  if (use.size() < 3) return f;
  Vec3 c = Vec3::Zero();
  for (auto i : use) c += pts[i];
  c /= static_cast<double>(use.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (auto i : use) {
    const Vec3 d = pts[i] - c;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);  // eigenvalues ascending
  const Eigen::Vector3d lam = es.eigenvalues();
  if (!(lam(1) > 0)) return f;
  Vec3 n = es.eigenvectors().col(0).normalized();
  if (n.z() < 0) n = -n;
  f.centroid = c;
  f.normal = n;
  // Angle between plane and axis = 90° − angle(normal, axis) = asin(|n_z|).
  f.angle_to_axis_deg = std::asin(std::min(1.0, std::abs(n.z()))) * kDeg;
  f.planarity = 1.0 - lam(0) / lam(1);
  f.valid = true;
  return f;
}

}  // namespace

PlaneFit fit_failure_plane(std::span<const Vec3> points, double keep_fraction, int trim_passes) {
  std::vector<std::size_t> use(points.size());
  std::iota(use.begin(), use.end(), std::size_t{0});
  PlaneFit f = fit(points, use);
  for (int pass = 0; pass < trim_passes && f.valid; ++pass) {
    const auto keep = static_cast<std::size_t>(std::ceil(keep_fraction * static_cast<double>(use.size())));
    if (keep < 3 || keep >= use.size()) break;
    std::vector<double> dist(points.size());
    for (auto i : use) dist[i] = std::abs((points[i] - f.centroid).dot(f.normal));
    // Stable order for equal distances keeps the result independent of sort implementation details.
    std::stable_sort(use.begin(), use.end(), [&](std::size_t a, std::size_t b) { return dist[a] < dist[b]; });
    use.resize(keep);
    std::sort(use.begin(), use.end());
    f = fit(points, use);
  }
  return f;
}

}  // namespace rockdem::measure
