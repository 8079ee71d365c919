#include "specimen/specimen_file.h"

#include <fmt/core.h>

#include <cstdint>
#include <unordered_set>

#include "io/hdf5_file.h"
#include "io/specimen_file.h"
#include "specimen/bonding.h"

namespace rockdem {

namespace {
constexpr const char* kFormat = "rockdem-specimen";
constexpr std::int64_t kFormatVersion = 2;  // 2: the /specimen group shared with run files
constexpr const char* kGroup = "/specimen";
}  // namespace

void write_specimen(const std::string& path, const Specimen& s) {
  try {
    Hdf5File f(path, Hdf5File::Mode::Create);
    f.set_attribute("/", "format", std::string(kFormat));
    f.set_attribute("/", "format_version", kFormatVersion);
    f.set_attribute("/", "written_by", code_version());
    Specimen copy = s;
    if (copy.provenance.code_version.empty()) copy.provenance.code_version = code_version();
    write_specimen_group(f, kGroup, copy);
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
    if (!f.exists(kGroup)) throw bad("not a rockdem specimen (no /specimen group)");
    s = read_specimen_group(f, kGroup);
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
