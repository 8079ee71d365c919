// The elastic prism between two platens, solved with deal.II (prism_elasticity.cpp; docs/fem.md).
//
// This header stays free of deal.II so that the command line and the tests compile quickly; the solver
// itself, written in the manner of the deal.II tutorials (step-8, step-17, step-18), is in the .cpp.
#pragma once

#include <mpi.h>

#include <array>
#include <string>
#include <vector>

#include "scene.h"

namespace rockfem {

struct PrismResults {
  // Discretisation.
  unsigned int degree = 0;
  unsigned int refinement = 0;
  double grading = 1.0;
  unsigned long long n_cells = 0;
  unsigned long long n_dofs = 0;
  unsigned int n_ranks = 0;

  // Solver.
  unsigned int solver_iterations = 0;
  double solver_residual = 0.0;  // final residual norm relative to the right-hand side

  // Results. Forces are compressive-positive: the force the prism exerts on a platen.
  double axial_strain = 0.0;                // delta / H
  double reaction_force_N = 0.0;            // top platen, residual method
  double reaction_force_bottom_N = 0.0;     // bottom platen, residual method (equilibrium check)
  double reaction_force_traction_N = 0.0;   // top platen, integral of sigma_zz over the face
  double apparent_modulus_Pa = 0.0;         // (F / (L B)) / (delta / H), F by the residual method
  double apparent_modulus_traction_Pa = 0.0;
  double lateral_strain_x = 0.0;  // (mean u_x on x = L - mean u_x on x = 0) / L; positive = bulging
  double lateral_strain_y = 0.0;
  double lateral_strain = 0.0;    // mean of the two
  double apparent_poisson_ratio = 0.0;  // lateral_strain / axial_strain

  // Frictionless platens only: the exact linear field and force (uniaxial stress) and the largest
  // nodal deviation of the FE field from it (m). NaN for bonded platens.
  double exact_reaction_force_N = 0.0;
  double exact_field_max_error_m = 0.0;

  // Displacement (m) at the requested points; `point_found` is false for a point outside the prism.
  std::vector<std::array<double, 3>> point_displacements;
  std::vector<bool> point_found;

  // Wall-clock times (s), maximum over ranks.
  double setup_s = 0.0;
  double assemble_s = 0.0;
  double solve_s = 0.0;
  double postprocess_s = 0.0;
  double wall_s = 0.0;

  std::string vtu_record;  // the .pvtu written, empty if none
};

struct SolveOptions {
  std::vector<std::array<double, 3>> points;  // where to evaluate the displacement
  bool write_vtu = false;                     // write <output_dir>/solution_<counter>.pvtu (+ one .vtu per rank)
  unsigned int vtu_counter = 0;
};

// Builds the mesh of `scene`, assembles, solves and post-processes on the ranks of `comm`.
// Collective: every rank of `comm` must call it with the same arguments; all get the same results.
PrismResults solve_prism(const FemScene& scene, MPI_Comm comm, const SolveOptions& options = {});

// Points from a text file: "x y z" (m) per line; blank lines and lines starting with '#' are skipped.
// Throws SceneError naming file and line for a malformed line.
std::vector<std::array<double, 3>> read_points_file(const std::string& path);

}  // namespace rockfem
