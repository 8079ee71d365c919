// rockfem: the deal.II finite-element reference of the rock prism (docs/fem.md).
//
//   rockfem run SCENE [--out DIR] [--points FILE] [--set key=value ...] [--no-vtu]
//   rockfem convergence SCENE [--levels 1,2,3,4] [--out DIR] [--set key=value ...]
//   rockfem schema
//
// Runs under mpirun -np N. Exit status: 0 success, 2 bad input (scene, points file, command line),
// 1 any other failure.
#include <CLI/CLI.hpp>
#include <deal.II/base/mpi.h>
#include <fmt/core.h>

#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "convergence.h"
#include "prism_elasticity.h"
#include "scene.h"
#include "summary.h"

namespace {

struct Options {
  std::string scene;
  std::string out;
  std::string points;
  std::vector<std::string> set;
  std::vector<unsigned int> levels;
  bool no_vtu = false;
};

rockfem::FemScene load(const Options& options) {
  std::vector<std::string> overrides = options.set;
  if (!options.out.empty()) overrides.push_back(fmt::format("fem.output_dir = '{}'", options.out));
  if (!options.levels.empty()) {
    std::string list;
    for (const unsigned int level : options.levels) list += (list.empty() ? "" : ", ") + std::to_string(level);
    overrides.push_back("fem.convergence_levels = [" + list + "]");
  }
  if (options.no_vtu) overrides.push_back("fem.write_vtu = false");
  return rockfem::read_scene_file(options.scene, overrides);
}

// A points file named in the scene is relative to the scene's folder; one given on the command line is
// relative to the working directory.
std::string points_path(const Options& options, const rockfem::FemScene& scene) {
  if (!options.points.empty()) return options.points;
  if (scene.points_file.empty()) return {};
  const std::filesystem::path p(scene.points_file);
  return p.is_absolute() ? p.string() : (std::filesystem::path(options.scene).parent_path() / p).string();
}

int run(const rockfem::FemScene& scene, rockfem::SolveOptions solve, MPI_Comm comm, bool root) {
  solve.write_vtu = scene.write_vtu;
  const rockfem::PrismResults r = rockfem::solve_prism(scene, comm, solve);
  if (root) {
    rockfem::write_text_file(scene.output_dir + "/summary.json", rockfem::summary_json(scene, r));
    if (!solve.points.empty())
      rockfem::write_text_file(scene.output_dir + "/points.txt", rockfem::points_table(solve.points, r));
    fmt::print("rockfem: {} platens, Q{}, refinement {}, grading {}: {} cells, {} dofs on {} rank(s)\n",
               rockfem::to_string(scene.platen), scene.degree, scene.refinement, scene.grading, r.n_cells, r.n_dofs,
               r.n_ranks);
    fmt::print("  CG + AMG: {} iterations, relative residual {:.2e}\n", r.solver_iterations, r.solver_residual);
    fmt::print("  reaction force     {:.9e} N (residual), {:.9e} N (traction), bottom {:.9e} N\n",
               r.reaction_force_N, r.reaction_force_traction_N, r.reaction_force_bottom_N);
    fmt::print("  apparent modulus   {:.9e} Pa (E = {:.6e} Pa, ratio {:.6f})\n", r.apparent_modulus_Pa,
               scene.youngs_modulus, r.apparent_modulus_Pa / scene.youngs_modulus);
    fmt::print("  lateral strain     {:.6e} (x {:.6e}, y {:.6e}), apparent Poisson ratio {:.6f}\n",
               r.lateral_strain, r.lateral_strain_x, r.lateral_strain_y, r.apparent_poisson_ratio);
    if (scene.platen == rockfem::PlatenCondition::frictionless)
      fmt::print("  exact (uniaxial)   {:.9e} N; largest nodal deviation from the exact field {:.2e} m\n",
                 r.exact_reaction_force_N, r.exact_field_max_error_m);
    fmt::print("  wall time {:.3f} s (setup {:.3f}, assemble {:.3f}, solve {:.3f}, post {:.3f})\n", r.wall_s,
               r.setup_s, r.assemble_s, r.solve_s, r.postprocess_s);
    fmt::print("  wrote {}/summary.json{}{}\n", scene.output_dir, solve.points.empty() ? "" : ", points.txt",
               r.vtu_record.empty() ? "" : ", " + r.vtu_record);
  }
  return 0;
}

int convergence(const rockfem::FemScene& scene, MPI_Comm comm, bool root) {
  const rockfem::ConvergenceStudy study = rockfem::run_convergence_study(scene, comm);
  if (root) {
    rockfem::write_text_file(scene.output_dir + "/convergence.json", rockfem::convergence_json(scene, study));
    rockfem::write_text_file(scene.output_dir + "/convergence.csv", rockfem::convergence_csv(study));
    fmt::print("rockfem convergence: {} platens, Q{}, grading {}; {} against the {} value {:.9e}\n",
               rockfem::to_string(scene.platen), scene.degree, scene.grading, study.quantity, study.reference_kind,
               study.reference_value);
    fmt::print("  {:>5} {:>10} {:>18} {:>11} {:>7} {:>6} {:>9}\n", "level", "dofs", study.quantity, "rel. error",
               "order", "iters", "wall_s");
    for (const auto& row : study.rows)
      fmt::print("  {:>5} {:>10} {:>18.10e} {:>11.3e} {:>7} {:>6} {:>9.3f}\n", row.refinement, row.n_dofs, row.value,
                 row.relative_error,
                 std::isfinite(row.observed_order) ? fmt::format("{:.3f}", row.observed_order) : "-",
                 row.solver_iterations, row.wall_s);
    fmt::print("  wrote {0}/convergence.json, {0}/convergence.csv\n", scene.output_dir);
  }
  return 0;
}

// The output folder must be creatable before any work is done: the nearest existing ancestor has to be a
// writable folder (checked, not created, so that bad input writes nothing).
void check_output_dir(const std::string& dir) {
  std::filesystem::path p = std::filesystem::absolute(dir);
  while (!std::filesystem::exists(p) && p.has_parent_path() && p != p.parent_path()) p = p.parent_path();
  if (!std::filesystem::is_directory(p) || access(p.c_str(), W_OK) != 0)
    throw rockfem::SceneError(fmt::format("key 'fem.output_dir': given \"{}\", expected a folder that can be created "
                                          "and written ({} is not a writable folder)",
                                          dir, p.string()));
}

// Before MPI_Init the rank is known only from the launcher's environment; print bad-input messages once.
bool launcher_rank_is_zero() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"})
    if (const char* value = std::getenv(name)) return std::string(value) == "0";
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rockfem: deal.II linear-elastic reference of the rock prism between two platens "
               "(runs under mpirun -np N)"};
  app.set_version_flag("--version", fmt::format("rockfem {} ({})", ROCKFEM_VERSION, ROCKFEM_GIT_REVISION));
  app.footer("\n" + rockfem::schema_text() +
             "\nOutputs in fem.output_dir: summary.json, points.txt, solution_00.pvtu + solution_00.<rank>.vtu (run);\n"
             "convergence.json, convergence.csv (convergence). Exit status 2 on bad input.");
  app.require_subcommand(1, 1);

  Options options;
  auto add_scene_options = [&options](CLI::App* sub) {
    sub->add_option("scene", options.scene, "TOML scene file (the one rockdem reads, with a [fem] table)")
        ->required();
    sub->add_option("--out", options.out, "output folder (overrides fem.output_dir)");
    sub->add_option("--set", options.set, "override a scene key, TOML value: --set fem.degree=2");
  };
  CLI::App* run_cmd = app.add_subcommand("run", "solve one mesh: forces, modulus, lateral strain, points, VTU");
  add_scene_options(run_cmd);
  run_cmd->add_option("--points", options.points, "text file, x y z (m) per line (overrides fem.points_file)");
  run_cmd->add_flag("--no-vtu", options.no_vtu, "do not write the VTU files");
  CLI::App* conv_cmd = app.add_subcommand("convergence", "solve a sequence of meshes: error, observed order, cost");
  add_scene_options(conv_cmd);
  conv_cmd->add_option("--levels", options.levels, "refinement levels (overrides fem.convergence_levels)")
      ->delimiter(',');
  CLI::App* schema_cmd = app.add_subcommand("schema", "print every scene key with unit, range and default");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (schema_cmd->parsed()) {
    fmt::print("{}", rockfem::schema_text());
    return 0;
  }

  // The input is read and checked before MPI starts, so that a bad scene costs no start-up and writes nothing.
  rockfem::FemScene scene;
  rockfem::SolveOptions solve;
  try {
    scene = load(options);
    check_output_dir(scene.output_dir);
    const std::string points_file = run_cmd->parsed() ? points_path(options, scene) : std::string();
    if (!points_file.empty()) solve.points = rockfem::read_points_file(points_file);
  } catch (const rockfem::SceneError& e) {
    if (launcher_rank_is_zero()) fmt::print(stderr, "rockfem: error: {}\n", e.what());
    return 2;
  }

  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm comm = MPI_COMM_WORLD;
  const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  try {
    return run_cmd->parsed() ? run(scene, solve, comm, root) : convergence(scene, comm, root);
  } catch (const std::exception& e) {
    fmt::print(stderr, "rockfem: error on rank {}: {}\n", dealii::Utilities::MPI::this_mpi_process(comm), e.what());
    MPI_Abort(comm, 1);
    return 1;
  }
}
