// Small scenes shared by the FEM tests.
#pragma once

#include <fmt/core.h>

#include <string>

#include "scene.h"

namespace rockfem::test {

// The seed-001 prism (100 x 100 x 200 mm) with an isotropic material; the [fem] lines are appended.
inline FemScene prism(const std::string& fem_lines, double axial_strain = 1e-3) {
  const std::string text = fmt::format(
      "[specimen]\nlength = 0.1\nwidth = 0.1\nheight = 0.2\n[loading]\naxial_strain = {}\n[fem]\n"
      "write_vtu = false\n{}\n",
      axial_strain, fem_lines);
  return read_scene_string(text, "test.toml");
}

inline constexpr const char* kIsotropic = "youngs_modulus = 50e9\npoisson_ratio = 0.25\n";

}  // namespace rockfem::test
