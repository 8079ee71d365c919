// Reading the [fem] part of a scene: every bad value is reported with file, line, key, given, expected.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "fem_test_scenes.h"
#include "prism_elasticity.h"
#include "scene.h"

namespace rockfem {
namespace {

using test::kIsotropic;
using test::prism;

// The message of the SceneError that reading `fem_lines` raises ("" if none).
std::string error_of(const std::string& fem_lines, double axial_strain = 1e-3) {
  try {
    prism(fem_lines, axial_strain);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(FemScene, IsotropicConstantsGiveLameCubicConstants) {
  const FemScene s = prism(kIsotropic);
  // lambda = E nu / ((1 + nu)(1 - 2 nu)) = 20 GPa, mu = E / (2 (1 + nu)) = 20 GPa for E = 50 GPa, nu = 0.25.
  EXPECT_NEAR(s.c11, 60e9, 1e-6);
  EXPECT_NEAR(s.c12, 20e9, 1e-6);
  EXPECT_NEAR(s.c44, 20e9, 1e-6);
  // The cubic [100] formulas give back E and nu for an isotropic tensor (round-off only).
  EXPECT_NEAR(s.axial_modulus() / 50e9, 1.0, 1e-14);
  EXPECT_NEAR(s.axial_poisson_ratio(), 0.25, 1e-14);
  EXPECT_NEAR(s.platen_displacement, 1e-3 * 0.2, 1e-18);
  EXPECT_EQ(s.platen, PlatenCondition::bonded);
  const auto cells = s.resolved_base_cells();
  EXPECT_EQ(cells[0], 1u);
  EXPECT_EQ(cells[1], 1u);
  EXPECT_EQ(cells[2], 2u);
}

TEST(FemScene, OutOfRangeValueNamesFileLineKeyGivenExpected) {
  // Line 9 is the first [fem] line after the header lines that test::prism writes.
  EXPECT_EQ(error_of(std::string("degree = 3\n") + kIsotropic),
            "test.toml:9: key 'fem.degree': given 3, expected an integer in [1, 2]");
  EXPECT_EQ(error_of("youngs_modulus = -1.0\npoisson_ratio = 0.25\n"),
            "test.toml:9: key 'fem.youngs_modulus': given -1.0, expected a number in (0, 1e+13]");
  EXPECT_EQ(error_of("youngs_modulus = 1e9\npoisson_ratio = 0.5\n"),
            "test.toml:10: key 'fem.poisson_ratio': given 0.5, expected a number in (-1, 0.5)");
  EXPECT_EQ(error_of(std::string("platen = \"glued\"\n") + kIsotropic),
            "test.toml:9: key 'fem.platen': given \"glued\", expected one of \"frictionless\" \"bonded\"");
  EXPECT_EQ(error_of(std::string("grading = \"2\"\n") + kIsotropic),
            "test.toml:9: key 'fem.grading': given \"2\", expected a number in [1, 4]");
  EXPECT_EQ(error_of(kIsotropic, 0.5), "test.toml:6: key 'loading.axial_strain': given 0.5, expected a number in (0, 0.1]");
}

TEST(FemScene, UnknownKeySuggestsTheNearestOne) {
  EXPECT_EQ(error_of("youngs_modulos = 1e9\npoisson_ratio = 0.2\n"),
            "test.toml:9: unknown key 'fem.youngs_modulos', expected a key of [fem] (did you mean "
            "'fem.youngs_modulus'?); rockfem schema lists them");
}

TEST(FemScene, MissingAndContradictoryKeys) {
  EXPECT_NE(error_of("poisson_ratio = 0.2\n").find("key 'fem.youngs_modulus' is missing"), std::string::npos);
  EXPECT_NE(error_of(std::string("c11 = 1e9\n") + kIsotropic).find("no cubic constant"), std::string::npos);
  EXPECT_NE(error_of("material = \"cubic\"\nc11 = 1e9\nc12 = 2e9\nc44 = 1e9\n").find("positive definite"),
            std::string::npos);
  EXPECT_NE(error_of(std::string("convergence_levels = [1, 3, 4]\n") + kIsotropic).find("consecutive"),
            std::string::npos);
  try {
    read_scene_string("[specimen]\nheight = 0.2\n[loading]\naxial_strain = 1e-3\nplaten_displacement = 1e-4\n"
                      "[fem]\nyoungs_modulus = 1e9\npoisson_ratio = 0.2\n",
                      "both.toml");
    FAIL() << "both loading keys accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("both.toml:4: key 'loading.axial_strain'"), std::string::npos) << e.what();
  }
  try {
    read_scene_string("[specimen]\nheight = 0.2\n", "nofem.toml");
    FAIL() << "scene without [fem] accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("[fem] is missing"), std::string::npos);
  }
}

TEST(FemScene, OverridesApplyBeforeTheChecks) {
  const std::string text = std::string("[fem]\n") + kIsotropic;
  EXPECT_EQ(read_scene_string(text, "o.toml", {"fem.degree=2", "fem.platen=\"frictionless\""}).degree, 2u);
  try {
    read_scene_string(text, "o.toml", {"fem.degree=5"});
    FAIL() << "override out of range accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("o.toml (--set): key 'fem.degree': given 5"), std::string::npos)
        << e.what();
  }
}

TEST(FemScene, PointsFileReportsTheBadLine) {
  const std::string path = ::testing::TempDir() + "rockfem_points.txt";
  {
    std::ofstream out(path);
    out << "# x y z\n0.05 0.05 0.1\n\n0.01 0.02\n";
  }
  try {
    read_points_file(path);
    FAIL() << "malformed points file accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":4:"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace rockfem
