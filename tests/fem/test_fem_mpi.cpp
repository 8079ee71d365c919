// Run under mpirun -np 2 (CTest case fem.mpi.two_ranks): the same scene solved on the distributed mesh
// over all ranks and, on each rank alone, over MPI_COMM_SELF must agree to solver tolerance.
#include <deal.II/base/mpi.h>
#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "fem_test_scenes.h"
#include "prism_elasticity.h"

namespace rockfem {
namespace {

// CG stops at |r| <= 1e-12 |b|; the partition changes the AMG hierarchy and the summation order, so the
// two solutions differ by the algebraic error only: 1e-9 relative on forces, strains and point values.
constexpr double kTolerance = 1e-9;

class TwoRanks : public ::testing::TestWithParam<std::string> {};

TEST_P(TwoRanks, AgreeWithOneRank) {
  ASSERT_GE(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), 2u) << "run this test under mpirun -np 2";
  const FemScene s = test::prism(GetParam() + test::kIsotropic);
  SolveOptions options;
  options.points = {{0.05, 0.05, 0.1}, {0.0, 0.0, 0.05}, {0.1, 0.1, 0.2}, {0.031, 0.077, 0.142}, {0.1, 0.05, 0.1}};
  const PrismResults all = solve_prism(s, MPI_COMM_WORLD, options);
  const PrismResults one = solve_prism(s, MPI_COMM_SELF, options);
  EXPECT_EQ(all.n_ranks, dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD));
  EXPECT_EQ(one.n_ranks, 1u);
  EXPECT_EQ(all.n_dofs, one.n_dofs);
  EXPECT_NEAR(all.reaction_force_N / one.reaction_force_N, 1.0, kTolerance);
  EXPECT_NEAR(all.reaction_force_traction_N / one.reaction_force_traction_N, 1.0, kTolerance);
  EXPECT_NEAR(all.lateral_strain / one.lateral_strain, 1.0, kTolerance);
  const double scale = s.platen_displacement;
  for (std::size_t k = 0; k < options.points.size(); ++k) {
    ASSERT_TRUE(all.point_found[k] && one.point_found[k]);
    for (unsigned int c = 0; c < 3; ++c)
      EXPECT_NEAR(all.point_displacements[k][c], one.point_displacements[k][c], kTolerance * scale)
          << "point " << k << " component " << c;
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, TwoRanks,
                         ::testing::Values("platen = \"bonded\"\ndegree = 1\nrefinement = 3\ngrading = 2\n",
                                           "platen = \"bonded\"\ndegree = 2\nrefinement = 1\n",
                                           "platen = \"frictionless\"\ndegree = 1\nrefinement = 2\n"));

}  // namespace
}  // namespace rockfem
