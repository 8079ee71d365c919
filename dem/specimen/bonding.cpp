#include "specimen/bonding.h"

#include "specimen/contact_pairs.h"

#include "rockdem/version.h"

#include <fmt/core.h>

#include <algorithm>
#include <stdexcept>

namespace rockdem {

std::size_t bond_near_pairs(Specimen& specimen, double gap_tolerance, const StrengthModel& model, std::uint64_t seed) {
  if (specimen.id.size() != specimen.size() || specimen.radius.size() != specimen.size())
    throw std::invalid_argument(fmt::format("bond_near_pairs: specimen has {} positions, {} ids, {} radii",
                                            specimen.size(), specimen.id.size(), specimen.radius.size()));
  const auto pairs = near_pairs(specimen.position, specimen.radius, gap_tolerance);
  specimen.bonds.clear();
  specimen.bonds.reserve(pairs.size());
  for (const NearPair& p : pairs) {
    const std::uint32_t a = specimen.id[p.i];
    const std::uint32_t b = specimen.id[p.j];
    specimen.bonds.push_back({std::min(a, b), std::max(a, b), 0.0, 0.0});
  }
  std::sort(specimen.bonds.begin(), specimen.bonds.end(),
            [](const BondSpec& x, const BondSpec& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
  assign_bond_strengths(specimen.bonds, model, seed);
  return specimen.bonds.size();
}

std::string code_version() { return fmt::format("rockdem {} ({})", kVersion, kGitRevision); }

}  // namespace rockdem
