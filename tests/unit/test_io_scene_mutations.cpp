// Robustness of the parser against arbitrary input: thousands of seeded random mutations of the shipped
// scenes (bytes replaced, deleted, duplicated; lines swapped) must each either load or throw SceneError
// with its fields filled in -- never another exception, a crash, or (under the sanitize preset) a
// memory error. A deterministic stand-in for the libFuzzer harness of issue 8.
#include <gsl/gsl_rng.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "io/scene.h"

namespace fs = std::filesystem;

namespace {

const fs::path kSourceDir = fs::path(__FILE__).parent_path().parent_path().parent_path();

std::string mutate(std::string s, gsl_rng* r) {
  const char* alphabet = "=[].\"#\n 0123456789eE+-_abcxyz,{}'\\\t";
  const int edits = 1 + static_cast<int>(gsl_rng_uniform_int(r, 4));
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const std::size_t at = gsl_rng_uniform_int(r, s.size());
    switch (gsl_rng_uniform_int(r, 4)) {
      case 0: s[at] = alphabet[gsl_rng_uniform_int(r, 34)]; break;
      case 1: s.erase(at, 1 + gsl_rng_uniform_int(r, 8)); break;
      case 2: s.insert(at, s.substr(at, 1 + gsl_rng_uniform_int(r, 16))); break;
      default: s[at] = static_cast<char>(gsl_rng_uniform_int(r, 256)); break;  // any byte, also invalid UTF-8
    }
  }
  return s;
}

}  // namespace

TEST(IoSceneMutations, EveryMutantLoadsOrGivesOneSceneError) {
  std::unique_ptr<gsl_rng, void (*)(gsl_rng*)> rng(gsl_rng_alloc(gsl_rng_mt19937), gsl_rng_free);
  gsl_rng_set(rng.get(), 20261214);
  int accepted = 0, rejected = 0;
  for (const char* name : {"default.toml", "seed000_regular.toml", "kaiser_cyclic.toml"}) {
    std::ifstream in(kSourceDir / "scenes" / name);
    std::ostringstream text;
    text << in.rdbuf();
    // Outputs would go to results/...: point them at a folder that exists so that the directory check
    // does not mask the mutations.
    const std::vector<std::string> overrides = {"output.directory=" + fs::temp_directory_path().string()};
    for (int i = 0; i < 700; ++i) {
      const std::string mutant = mutate(text.str(), rng.get());
      try {
        rockdem::parse_scene(mutant, name, overrides);
        ++accepted;
      } catch (const rockdem::SceneError& e) {
        ++rejected;
        ASSERT_EQ(e.file().rfind(name, 0) == 0 || e.file().rfind("--set", 0) == 0, true) << e.format();
        ASSERT_FALSE(e.given().empty()) << e.format();
        ASSERT_FALSE(e.expected().empty()) << e.format();
      }
    }
  }
  // Both outcomes occur, so the mutations neither all break the syntax nor all miss.
  EXPECT_GT(accepted, 50);
  EXPECT_GT(rejected, 500);
}
