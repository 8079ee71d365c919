// Validation (label `validation`, tens of seconds): the seed-001 prism between bonded platens, E = 49.4 GPa,
// nu = 0.223 (fem_reference/examples/prism_bonded.toml), on graded meshes with Q1 and Q2.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdio>

#include "convergence.h"
#include <fmt/core.h>

#include "scene.h"

#ifndef ROCKFEM_EXAMPLES
#error "ROCKFEM_EXAMPLES must name fem_reference/examples"
#endif

namespace rockfem {
namespace {

ConvergenceStudy study(unsigned int degree, const char* levels) {
  const FemScene s = read_scene_file(std::string(ROCKFEM_EXAMPLES) + "/prism_bonded.toml",
                                     {fmt::format("fem.degree={}", degree), std::string("fem.convergence_levels=") + levels,
                                      "fem.write_vtu=false"});
  ConvergenceStudy c = run_convergence_study(s, MPI_COMM_SELF);
  for (const auto& row : c.rows)
    std::printf("[ Q%u ] level %u dofs %llu E_app/E %.8f rel.err %.3e order %.3f wall %.2f s\n", degree,
                row.refinement, row.n_dofs, row.value / s.youngs_modulus, row.relative_error, row.observed_order,
                row.wall_s);
  return c;
}

// Monotone decrease, E < E_app < Ritz bound on every mesh fine enough, an observed order in the range the
// edge singularity allows, and the Q1 and Q2 extrapolations agreeing: two independent discretisations
// estimate the same limit. 2e-5 relative is about a third of the Q2 error left on its finest mesh.
TEST(FemValidation, BondedSeed001PrismQ1AndQ2AgreeOnTheLimit) {
  const double e = 49.4e9, bound = ritz_upper_bound_bonded(e, 0.223, 0.1, 0.2);
  const ConvergenceStudy q1 = study(1, "[2, 3, 4, 5]");
  const ConvergenceStudy q2 = study(2, "[1, 2, 3]");
  for (const ConvergenceStudy* c : {&q1, &q2}) {
    for (std::size_t i = 0; i < c->rows.size(); ++i) {
      EXPECT_GT(c->rows[i].value, e);
      EXPECT_LT(c->rows[i].value, bound);
      if (i > 0) {
        EXPECT_LT(c->rows[i].value, c->rows[i - 1].value);
      }
    }
    EXPECT_EQ(c->reference_kind, "richardson");
    EXPECT_GT(c->observed_order, 1.0);
    EXPECT_LT(c->observed_order, 4.0);
  }
  EXPECT_NEAR(q1.reference_value / q2.reference_value, 1.0, 2e-5);
  std::printf("limit E_app/E: Q1 %.7f, Q2 %.7f; Ritz bound %.7f\n", q1.reference_value / e, q2.reference_value / e,
              bound / e);
}

}  // namespace
}  // namespace rockfem
