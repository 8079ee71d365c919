#pragma once
// Specimen files (HDF5): a specimen made once and reused by several experiments.
//
// Layout (format "rockdem-specimen", version 1; SI units):
//   /                      attributes format, format_version, written_by (code version of the writer)
//   /particles/id          uint32 [N]       stable ids
//   /particles/position    double [N x 3]   m
//   /particles/radius      double [N]       m
//   /bonds/particles       uint32 [M x 2]   ids a < b
//   /bonds/tensile_strength double [M]      Pa
//   /bonds/shear_strength  double [M]       Pa
//   /box                   double [2 x 3]   lo, hi (m)
//   /provenance            group with attributes packing, seed (int64; the uint64 seed's bits), parameters,
//                          code_version
// Values are stored as IEEE doubles, so a round trip is exact bit for bit.
#include "specimen/specimen.h"

#include <stdexcept>
#include <string>

namespace rockdem {

class SpecimenFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Writes (or overwrites) `path`. An empty provenance.code_version is filled with this code's version.
void write_specimen(const std::string& path, const Specimen& specimen);
// Reads and checks a specimen file; a missing, corrupt or inconsistent file throws SpecimenFileError whose
// message names the file and what is wrong.
Specimen read_specimen(const std::string& path);

}  // namespace rockdem
