// The convergence study: see convergence.h.
#include "convergence.h"

#include <cmath>
#include <limits>

namespace rockfem {

double observed_order(double f_h, double f_h2, double f_h4) {
  const double ratio = (f_h - f_h2) / (f_h2 - f_h4);
  if (!(ratio > 0.0) || !std::isfinite(ratio)) return std::numeric_limits<double>::quiet_NaN();
  return std::log2(ratio);
}

double richardson_extrapolate(double f_h2, double f_h4, double p) {
  return f_h4 + (f_h4 - f_h2) / (std::pow(2.0, p) - 1.0);
}

double ritz_upper_bound_bonded(double youngs_modulus, double poisson_ratio, double side, double height) {
  const double nu = poisson_ratio;
  const double k = std::sqrt(24.0 * (1.0 + nu) / (1.0 - nu)) / side;
  const double phi = 2.0 / (k * height) * std::tanh(0.5 * k * height);
  return youngs_modulus / (1.0 - 2.0 * nu * nu / (1.0 - nu) * phi);
}

ConvergenceStudy run_convergence_study(const FemScene& scene, MPI_Comm comm) {
  ConvergenceStudy study;
  const bool modulus = scene.convergence_quantity == ConvergenceQuantity::apparent_modulus;
  study.quantity = modulus ? "apparent_modulus_Pa" : "reaction_force_N";

  for (const unsigned int level : scene.convergence_levels) {
    FemScene mesh = scene;
    mesh.refinement = level;
    ConvergenceRow row;
    row.results = solve_prism(mesh, comm);
    row.refinement = level;
    row.n_dofs = row.results.n_dofs;
    row.n_cells = row.results.n_cells;
    row.value = modulus ? row.results.apparent_modulus_Pa : row.results.reaction_force_N;
    row.solver_iterations = row.results.solver_iterations;
    row.wall_s = row.results.wall_s;
    study.rows.push_back(row);
  }

  auto& rows = study.rows;
  for (std::size_t i = 0; i < rows.size(); ++i)
    rows[i].observed_order = i < 2 ? std::numeric_limits<double>::quiet_NaN()
                                   : observed_order(rows[i - 2].value, rows[i - 1].value, rows[i].value);
  const std::size_t n = rows.size();
  study.observed_order = rows[n - 1].observed_order;

  if (scene.platen == PlatenCondition::frictionless) {
    // Uniaxial stress is exact: F = E_z eps L B.
    study.reference_kind = "exact";
    study.reference_value = modulus ? scene.axial_modulus() : rows[n - 1].results.exact_reaction_force_N;
  } else if (std::isfinite(study.observed_order) && study.observed_order > 0.0) {
    study.reference_kind = "richardson";
    study.reference_value = richardson_extrapolate(rows[n - 2].value, rows[n - 1].value, study.observed_order);
  } else {
    study.reference_kind = "finest";
    study.reference_value = rows[n - 1].value;
  }
  for (ConvergenceRow& row : rows) {
    row.error = std::abs(row.value - study.reference_value);
    row.relative_error = row.error / std::abs(study.reference_value);
  }
  return study;
}

}  // namespace rockfem
