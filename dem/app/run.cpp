// rockdem run SCENE [--out DIR] [--set key=value ...] [--threads N] [--force]: the compression experiment.
// rockdem run --resume DIR [--threads N]: continue a killed run from DIR/checkpoint.bin.
// Exit status: 0 done, 1 the run stopped on an error (what was recorded is kept), 2 bad input (nothing
// written), including a scene estimated beyond the resource limits without --force.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <system_error>
#include <unistd.h>
#include <vector>

#include "engine/simulation.h"
#include "io/hdf5_file.h"
#include "io/scene.h"
#include "io/scene_estimate.h"
#include "loading/compression_test.h"

#ifndef ROCKDEM_PLOT_SCRIPT
#define ROCKDEM_PLOT_SCRIPT "scripts/plot_run.py"
#endif

namespace rockdem::app {
namespace {

// The output directory must be creatable and writable before anything runs (nothing is written on error:
// an existing directory is probed without leaving a file, a missing one is only checked for its parent).
// The same test as the scene's output.directory check (io/scene.h), for --out.
std::string output_problem(const std::string& dir) {
  if (const auto p = output_directory_problem(dir)) return p->why;
  return {};
}

void print_results(const Summary& s) {
  const auto& j = s.json();
  auto num = [&](const char* a, const char* b) -> double {
    return j.contains(a) && j[a].contains(b) && j[a][b].is_number() ? j[a][b].get<double>() : std::numeric_limits<double>::quiet_NaN();
  };
  fmt::print("  UCS                {:.1f} MPa at strain {:.3e}\n", num("results", "ucs_Pa") / 1e6, num("results", "peak_strain"));
  fmt::print("  Young's modulus    {:.1f} GPa\n", num("results", "youngs_modulus_Pa") / 1e9);
  fmt::print("  Poisson's ratio    {:.3f} (x {:.3f}, y {:.3f})\n", num("results", "poisson_ratio"),
             num("results", "poisson_ratio_x"), num("results", "poisson_ratio_y"));
  fmt::print("  bond breaks        {} ({} tensile, {} shear)\n", num("results", "breaks_total"),
             num("results", "breaks_tensile"), num("results", "breaks_shear"));
  if (const double a = num("results", "failure_plane_angle_deg"); std::isfinite(a))
    fmt::print("  failure plane      {:.0f} deg to the axis (band search, z = {:.1f})\n", a,
               num("results", "failure_plane_significance_z"));
  else
    fmt::print("  failure plane      none: no band of breaks denser than uniform scatter (theory.md eq. 12)\n");
  fmt::print("  energy closure     {:.2e} (relative)\n", num("energy", "closure_error"));
  fmt::print("  performance        {:.0f} steps in {:.1f} s, {:.3g} particle-steps/s, {} threads\n",
             num("performance", "steps"), num("performance", "wall_s"), num("performance", "particle_steps_per_s"),
             num("performance", "threads"));
}

}  // namespace

void add_run_command(CLI::App& app) {
  struct Options {
    std::string scene, out, resume;
    std::vector<std::string> overrides;
    int threads = -1;
    bool quiet = false, force = false;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("run", "Run a compression experiment and write its results");
  auto* scene_opt = cmd->add_option("scene", opt->scene, "scene file (TOML)");
  auto* resume_opt = cmd->add_option("--resume", opt->resume, "continue the killed run in this folder (its checkpoint.bin)");
  scene_opt->excludes(resume_opt);
  cmd->add_flag("--force", opt->force, "run even when the estimated memory or run time exceeds the limits");
  cmd->add_option("--out", opt->out, "output folder (default: the scene's output.directory)");
  cmd->add_option("--set", opt->overrides, "override a key: --set dotted.key=value (repeatable)")->allow_extra_args(false);
  cmd->add_option("--threads", opt->threads, "OpenMP threads (default: the scene's numerics.threads)")->check(CLI::Range(0, 1024));
  cmd->add_flag("--quiet", opt->quiet, "no progress output");
  cmd->callback([opt] {
    const bool resuming = !opt->resume.empty();
    if (!resuming && opt->scene.empty()) {
      fmt::print(stderr, "rockdem: run needs a scene file (or --resume DIR)\n");
      throw CLI::RuntimeError(2);
    }
    if (resuming && (!opt->out.empty() || !opt->overrides.empty())) {
      fmt::print(stderr, "rockdem: --resume takes the scene, overrides and folder of the checkpoint; drop --out/--set\n");
      throw CLI::RuntimeError(2);
    }
    ResumeInfo info;
    if (resuming) {
      try {
        info = read_resume_info(opt->resume);
      } catch (const std::exception& e) {
        fmt::print(stderr, "rockdem: cannot resume '{}': {}\n", opt->resume, e.what());
        throw CLI::RuntimeError(2);
      }
      opt->scene = info.scene_path;
      opt->overrides = info.overrides;
      opt->out = opt->resume;
      if (opt->threads < 0) opt->threads = info.threads;
    }
    Scene scene;
    try {
      scene = load_scene(opt->scene, opt->overrides);
    } catch (const SceneError& e) {
      fmt::print(stderr, "rockdem: {}\n", e.format());
      throw CLI::RuntimeError(2);
    }
    if (resuming && scene.text != info.scene_text) {
      fmt::print(stderr, "rockdem: cannot resume '{}': the scene file '{}' changed since the run started\n", opt->resume,
                 scene.path);
      throw CLI::RuntimeError(2);
    }
    // Resource limits, before anything is written.
    const SceneEstimate estimate = estimate_scene(scene);
    if (const std::string why = resource_problem(estimate); !why.empty()) {
      if (!opt->force) {
        fmt::print(stderr, "rockdem: {}: {} (rockdem check shows the estimate; --force runs it anyway)\n", scene.path, why);
        throw CLI::RuntimeError(2);
      }
      fmt::print(stderr, "rockdem: {}: {}; running anyway (--force)\n", scene.path, why);
    }
    const std::string out = opt->out.empty() ? scene.output.directory : opt->out;
    const std::string out_key = opt->out.empty() ? "output.directory" : "--out";
    const std::string out_where = opt->out.empty() ? scene.path : std::string("command line");
    const auto refuse_out = [&](const std::string& why) {
      fmt::print(stderr, "rockdem: {}: key '{}': given \"{}\"; expected a folder that can be created and written ({})\n",
                 out_where, out_key, echo_for_message(out), why);
      throw CLI::RuntimeError(2);
    };
    if (!out.empty()) {
      if (const std::string why = output_problem(out); !why.empty()) refuse_out(why);
      // The output's size against the free space (an upper bound: to the strain limit, every bond broken).
      if (const DiskProblem d = disk_problem(estimate, free_output_bytes(out)); !d.key.empty()) {
        if (!opt->force) {
          fmt::print(stderr, "rockdem: {}: key '{}': given {}; expected a value whose output fits on the disk: {} "
                     "(rockdem check shows the estimate; --force runs it anyway)\n",
                     scene.path, d.key, d.key == "output.directory" ? "\"" + echo_for_message(out) + "\""
                     : fmt::format("{:g} s", d.key == "output.snapshot_interval" ? scene.output.snapshot_interval
                                                                                 : scene.measurement.series_interval),
                     d.why);
          throw CLI::RuntimeError(2);
        }
        fmt::print(stderr, "rockdem: {}: {}; running anyway (--force)\n", scene.path, d.why);
      }
      // Created here, so that a folder the system refuses (a race, a quota, a limit the check does not know)
      // is one message naming the key, not a raw "filesystem error" from inside the run.
      if (!resuming) {
        std::error_code ec;
        std::filesystem::create_directories(out, ec);
        if (ec) refuse_out(fmt::format("creating it failed: {}", ec.message()));
      }
    }
    RunOptions ro;
    ro.out_dir = out;
    ro.threads = opt->threads;
    ro.log = opt->quiet ? nullptr : stdout;
    ro.resume = resuming;
    ro.overrides = opt->overrides;
    RunResult r;
    errno = 0;
    try {
      r = run_compression_test(scene, ro);
    } catch (const TimeStepError& e) {
      fmt::print(stderr, "rockdem: {}: {}\n", scene.path, e.what());
      throw CLI::RuntimeError(2);
    } catch (const std::invalid_argument& e) {
      fmt::print(stderr, "rockdem: {}: {}\n", scene.path, e.what());
      throw CLI::RuntimeError(2);
    } catch (const std::runtime_error& e) {
      if (resuming) {
        fmt::print(stderr, "rockdem: cannot resume '{}': {}\n", opt->resume, e.what());
        throw CLI::RuntimeError(2);
      }
      // A run that could not be carried out (e.g. genesis used up its step budget): one message, exit 1,
      // instead of an uncaught exception (abort).
      const bool hdf5_on_full_disk = errno == ENOSPC && dynamic_cast<const Hdf5Error*>(&e) != nullptr;
      if (const std::string what = e.what(); hdf5_on_full_disk || what.find("No space left") != std::string::npos) {
        // A full disk: exit 1 as any failed run; what was written stays readable (run.h5 up to its last flush,
        // SWMR), and a checkpoint, if one was written, resumes once space is freed.
        fmt::print(stderr,
                   "rockdem: {}: the run stopped: the disk holding '{}' is full ({}); what was written there is "
                   "readable (run.h5 up to its last flush); free space and rerun, or `rockdem run --resume {}` if "
                   "it holds a checkpoint.bin\n",
                   scene.path, echo_for_message(out), what, echo_for_message(out));
        throw CLI::RuntimeError(1);
      }
      fmt::print(stderr, "rockdem: {}: the run failed: {}\n", scene.path, e.what());
      throw CLI::RuntimeError(1);
    }
    if (!opt->quiet) print_results(r.summary);
    if (!out.empty() && scene.output.figures && scene.output.hdf5) {
      // The figures are a convenience: when only they fail (a full disk, a missing matplotlib) the results
      // are complete, the exit status stays 0, and one line says so instead of the script's traceback.
      const std::string plot = fmt::format("/usr/bin/python3 '{}' '{}'", ROCKDEM_PLOT_SCRIPT, out);
      if (std::system((plot + " >/dev/null 2>&1").c_str()) != 0)
        fmt::print(stderr, "rockdem: the figures could not be made (the results are complete; `{}` shows why)\n", plot);
    }
    if (!out.empty() && !opt->quiet) fmt::print("rockdem: results in {}\n", std::filesystem::absolute(out).string());
    if (!r.completed) {
      fmt::print(stderr, "rockdem: the run stopped early: {}\n", r.error);
      throw CLI::RuntimeError(1);
    }
  });
}

}  // namespace rockdem::app
