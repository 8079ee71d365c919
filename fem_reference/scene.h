// rockfem scene: the part of a rockdem TOML scene that the FEM reference reads.
//
// rockfem reads the same scene file as rockdem. It takes the prism's size from [specimen], the platen
// displacement from [loading] and everything else from its own [fem] table (docs/fem.md lists the keys;
// `rockfem schema` prints them). Keys of [specimen] and [loading] that belong to the DEM are ignored
// here; an unknown key inside [fem] is an error. Every value is range-checked: a bad one raises
// SceneError naming file, line, key, what was given and what was expected (exit status 2 in rockfem).
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace rockfem {

// A bad scene: the message reads "file:line: key 'fem.degree': given 3, expected 1 or 2".
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class MaterialKind { isotropic, cubic };
enum class PlatenCondition { frictionless, bonded };
enum class ConvergenceQuantity { apparent_modulus, reaction_force };

struct FemScene {
  std::string source;  // file name (or "<string>") the scene came from

  // [specimen]: the prism x in [0, length], y in [0, width], z in [0, height] (m); loaded along z.
  double length = 0.1;
  double width = 0.1;
  double height = 0.2;

  // [loading]: shortening of the prism, positive in compression (m). Given either directly
  // (platen_displacement) or as axial_strain * height.
  double platen_displacement = 1e-3 * 0.2;

  // [fem] elastic constants (Pa). For `isotropic` the cubic constants are derived:
  // C11 = lambda + 2 mu, C12 = lambda, C44 = mu.
  MaterialKind material = MaterialKind::isotropic;
  double youngs_modulus = 0.0;
  double poisson_ratio = 0.0;
  double c11 = 0.0;
  double c12 = 0.0;
  double c44 = 0.0;

  // [fem] discretisation and solver.
  PlatenCondition platen = PlatenCondition::bonded;
  unsigned int degree = 1;                   // Q1 or Q2
  unsigned int refinement = 2;               // global refinements of the base mesh
  std::array<unsigned int, 3> base_cells{};  // cells of the base mesh along x, y, z; 0 = automatic
  double grading = 1.0;                      // mesh grading exponent toward the platen edges; 1 = uniform
  double solver_tolerance = 1e-12;           // CG: residual norm relative to the right-hand side
  unsigned int max_iterations = 10000;

  // [fem] output.
  std::string output_dir = "rockfem_out";
  bool write_vtu = true;
  std::string points_file;  // optional: x y z per line, displacement evaluated there

  // [fem] convergence study (rockfem convergence).
  std::vector<unsigned int> convergence_levels{1, 2, 3, 4};
  ConvergenceQuantity convergence_quantity = ConvergenceQuantity::apparent_modulus;

  // Derived quantities.
  double axial_strain() const { return platen_displacement / height; }
  // Young's modulus along z and Poisson's ratio nu_zx of the material (cubic: the [100] values).
  double axial_modulus() const;
  double axial_poisson_ratio() const;
  std::array<unsigned int, 3> resolved_base_cells() const;
};

// Reads and checks a scene. `overrides` are "key=value" strings (rockfem --set fem.degree=2), the value
// written as in TOML; they are applied before the checks.
FemScene read_scene_file(const std::string& path, const std::vector<std::string>& overrides = {});
FemScene read_scene_string(std::string_view text, const std::string& source_name,
                           const std::vector<std::string>& overrides = {});

// The scene keys with unit, range, default and description (rockfem schema, rockfem --help, docs/fem.md).
std::string schema_text();

std::string to_string(MaterialKind kind);
std::string to_string(PlatenCondition condition);
std::string to_string(ConvergenceQuantity quantity);

}  // namespace rockfem
