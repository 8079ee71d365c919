// rockfem's machine-readable outputs: the JSON summary of one solve, the convergence table (JSON and
// CSV) and the displacement at the requested points. Keys are listed in docs/fem.md.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "convergence.h"
#include "prism_elasticity.h"
#include "scene.h"

namespace rockfem {

std::string summary_json(const FemScene& scene, const PrismResults& results);
std::string convergence_json(const FemScene& scene, const ConvergenceStudy& study);
std::string convergence_csv(const ConvergenceStudy& study);
// "x y z ux uy uz" per point (m), NaN for a point outside the prism.
std::string points_table(const std::vector<std::array<double, 3>>& points, const PrismResults& results);

// Writes through a temporary file and a rename, so that a reader never sees half a file.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace rockfem
