#include "specimen/specimen_file.h"

#include "io/hdf5_file.h"
#include "specimen/bonding.h"

#include <fmt/core.h>

#include <cstdint>
#include <unordered_set>

namespace rockdem {

namespace {
constexpr const char* kFormat = "rockdem-specimen";
constexpr std::int64_t kFormatVersion = 1;
}  // namespace

void write_specimen(const std::string& path, const Specimen& s) {
  if (s.id.size() != s.size() || s.radius.size() != s.size())
    throw SpecimenFileError(fmt::format("writing specimen file '{}': {} positions, {} ids, {} radii", path, s.size(),
                                        s.id.size(), s.radius.size()));
  try {
    Hdf5File f(path, Hdf5File::Mode::Create);
    f.set_attribute("/", "format", std::string(kFormat));
    f.set_attribute("/", "format_version", kFormatVersion);
    f.set_attribute("/", "written_by", code_version());

    std::vector<double> xyz;
    xyz.reserve(3 * s.size());
    for (const Vec3& x : s.position) xyz.insert(xyz.end(), {x.x(), x.y(), x.z()});
    f.write("/particles/id", s.id);
    f.write("/particles/position", xyz, 3);
    f.write("/particles/radius", s.radius);

    std::vector<std::uint32_t> ab;
    std::vector<double> tensile, shear;
    ab.reserve(2 * s.bonds.size());
    for (const BondSpec& b : s.bonds) {
      ab.insert(ab.end(), {b.a, b.b});
      tensile.push_back(b.tensile_strength);
      shear.push_back(b.shear_strength);
    }
    f.write("/bonds/particles", ab, 2);
    f.write("/bonds/tensile_strength", tensile);
    f.write("/bonds/shear_strength", shear);

    f.write("/box", std::vector<double>{s.box.lo.x(), s.box.lo.y(), s.box.lo.z(), s.box.hi.x(), s.box.hi.y(), s.box.hi.z()}, 3);

    f.create_group("/provenance");
    f.set_attribute("/provenance", "packing", s.provenance.packing);
    f.set_attribute("/provenance", "seed", static_cast<std::int64_t>(s.provenance.seed));
    f.set_attribute("/provenance", "parameters", s.provenance.parameters);
    f.set_attribute("/provenance", "code_version",
                    s.provenance.code_version.empty() ? code_version() : s.provenance.code_version);
    f.flush();
  } catch (const Hdf5Error& e) {
    throw SpecimenFileError(fmt::format("writing specimen file '{}': {}", path, e.what()));
  }
}

Specimen read_specimen(const std::string& path) {
  auto bad = [&](const std::string& what) { return SpecimenFileError(fmt::format("specimen file '{}': {}", path, what)); };
  Specimen s;
  try {
    Hdf5File f(path, Hdf5File::Mode::ReadOnly);
    if (!f.exists("/particles") || f.string_attribute("/", "format") != kFormat)
      throw bad(fmt::format("not a rockdem specimen (no '{}' format attribute)", kFormat));
    const std::int64_t version = f.int_attribute("/", "format_version");
    if (version != kFormatVersion) throw bad(fmt::format("format version {} is not supported (expected {})", version, kFormatVersion));

    std::size_t cols = 0;
    s.id = f.read_uint32("/particles/id");
    const auto xyz = f.read_double("/particles/position", &cols);
    if (cols != 3) throw bad(fmt::format("/particles/position has {} columns, expected 3", cols));
    s.radius = f.read_double("/particles/radius");
    const std::size_t n = s.id.size();
    if (xyz.size() != 3 * n || s.radius.size() != n)
      throw bad(fmt::format("{} ids, {} positions, {} radii", n, xyz.size() / 3, s.radius.size()));
    s.position.resize(n);
    for (std::size_t i = 0; i < n; ++i) s.position[i] = Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);

    const auto ab = f.read_uint32("/bonds/particles", &cols);
    if (cols != 2) throw bad(fmt::format("/bonds/particles has {} columns, expected 2", cols));
    const auto tensile = f.read_double("/bonds/tensile_strength");
    const auto shear = f.read_double("/bonds/shear_strength");
    const std::size_t m = ab.size() / 2;
    if (tensile.size() != m || shear.size() != m)
      throw bad(fmt::format("{} bonds but {} tensile and {} shear strengths", m, tensile.size(), shear.size()));
    s.bonds.resize(m);
    for (std::size_t k = 0; k < m; ++k) s.bonds[k] = {ab[2 * k], ab[2 * k + 1], tensile[k], shear[k]};

    const auto box = f.read_double("/box", &cols);
    if (box.size() != 6 || cols != 3) throw bad("/box must be 2 x 3 (lo, hi)");
    s.box = {Vec3(box[0], box[1], box[2]), Vec3(box[3], box[4], box[5])};

    s.provenance.packing = f.string_attribute("/provenance", "packing");
    s.provenance.seed = static_cast<std::uint64_t>(f.int_attribute("/provenance", "seed"));
    s.provenance.parameters = f.string_attribute("/provenance", "parameters");
    s.provenance.code_version = f.string_attribute("/provenance", "code_version");
  } catch (const Hdf5Error& e) {
    throw SpecimenFileError(fmt::format("reading specimen file '{}': {}", path, e.what()));
  }

  // Consistency: unique ids, positive radii, bonds between existing distinct particles.
  std::unordered_set<std::uint32_t> ids(s.id.begin(), s.id.end());
  if (ids.size() != s.id.size()) throw bad("particle ids are not unique");
  for (std::size_t i = 0; i < s.size(); ++i)
    if (!(s.radius[i] > 0.0)) throw bad(fmt::format("particle {} has radius {}", s.id[i], s.radius[i]));
  for (const BondSpec& b : s.bonds)
    if (b.a == b.b || !ids.count(b.a) || !ids.count(b.b))
      throw bad(fmt::format("bond ({}, {}) does not join two distinct particles of the specimen", b.a, b.b));
  return s;
}

}  // namespace rockdem
