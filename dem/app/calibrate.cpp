// rockdem calibrate SCENE --target-E Pa --target-ucs Pa [--params key=initial:lower:upper ...] [--set k=v ...]
//                         [--max-evals N] [--tolerance rel] [--out DIR] [--threads N]
// Calibrates micro-parameters the papers do not give on E and UCS only (measure/calibration.h): each
// evaluation is one full compression run of the scene with the parameter values as overrides; GSL's
// Nelder-Mead simplex over ln(values) minimises ln²(E/E*) + ln²(UCS/UCS*). Writes DIR/calibration.json
// (every evaluation, the best values, and a line of --set overrides that reproduces the best run) and
// prints the same. Exit status: 0 converged, 1 not converged within the budget (results still written), 2 bad input.
#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "io/scene.h"
#include "loading/compression_test.h"
#include "measure/calibration.h"

namespace rockdem::app {
namespace {

// "key=initial:lower:upper" (bounds optional: a decade either side of the initial value).
measure::CalibrationParameter parse_parameter(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw std::invalid_argument(fmt::format("--params '{}': expected key=initial[:lower:upper]", text));
  measure::CalibrationParameter p;
  p.key = text.substr(0, eq);
  std::vector<double> v;
  std::size_t pos = eq + 1;
  while (pos <= text.size()) {
    const auto colon = text.find(':', pos);
    const std::string part = text.substr(pos, colon == std::string::npos ? std::string::npos : colon - pos);
    try {
      v.push_back(std::stod(part));
    } catch (const std::exception&) {
      throw std::invalid_argument(fmt::format("--params '{}': '{}' is not a number", text, part));
    }
    if (colon == std::string::npos) break;
    pos = colon + 1;
  }
  if (v.size() != 1 && v.size() != 3) throw std::invalid_argument(fmt::format("--params '{}': expected key=initial[:lower:upper]", text));
  p.initial = v[0];
  p.lower = v.size() == 3 ? v[1] : v[0] / 10.0;
  p.upper = v.size() == 3 ? v[2] : v[0] * 10.0;
  return p;
}

std::vector<std::string> overrides_for(const std::vector<measure::CalibrationParameter>& params, const std::vector<double>& values) {
  std::vector<std::string> o;
  for (std::size_t i = 0; i < params.size(); ++i) o.push_back(fmt::format("{}={:.6g}", params[i].key, values[i]));
  return o;
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  struct Options {
    std::string scene, out = "calibration";
    std::vector<std::string> overrides, params;
    double target_e = 0, target_ucs = 0;
    measure::CalibrationSettings settings;
    int threads = -1;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("calibrate", "Calibrate micro-parameters on a target Young's modulus and UCS");
  cmd->add_option("scene", opt->scene, "scene file (TOML)")->required();
  cmd->add_option("--target-E", opt->target_e, "Pa, target Young's modulus")->required()->check(CLI::PositiveNumber);
  cmd->add_option("--target-ucs", opt->target_ucs, "Pa, target uniaxial compressive strength")->required()->check(CLI::PositiveNumber);
  cmd->add_option("--params", opt->params,
                  "parameter to calibrate: key=initial[:lower:upper] (repeatable; default bonds.modulus and "
                  "bonds.radius_multiplier from the scene)");
  cmd->add_option("--set", opt->overrides, "fixed override: --set dotted.key=value (repeatable)");
  cmd->add_option("--max-evals", opt->settings.max_evaluations, "budget of compression runs")->check(CLI::Range(1, 10000));
  cmd->add_option("--tolerance", opt->settings.tolerance, "stop when E and UCS are both within this relative error")->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--step", opt->settings.initial_step, "initial simplex size in ln units")->check(CLI::Range(1e-3, 3.0));
  cmd->add_option("--out", opt->out, "folder for calibration.json and the run of each evaluation");
  cmd->add_option("--threads", opt->threads, "OpenMP threads per run")->check(CLI::Range(0, 1024));
  cmd->callback([opt] {
    std::vector<measure::CalibrationParameter> params;
    Scene base;
    try {
      base = load_scene(opt->scene, opt->overrides);
      if (opt->params.empty()) {
        params.push_back({"bonds.modulus", base.bonds.modulus, base.bonds.modulus / 10, base.bonds.modulus * 10});
        const double l = base.bonds.radius_multiplier;
        params.push_back({"bonds.radius_multiplier", l, std::max(0.05, l / 10), std::min(1.0, l * 10)});
      }
      for (const auto& t : opt->params) params.push_back(parse_parameter(t));
      // Check every key and both bounds before spending runs on them.
      for (const auto bound : {0, 1, 2}) {
        std::vector<std::string> o = opt->overrides;
        for (const auto& p : params)
          o.push_back(fmt::format("{}={:.6g}", p.key, bound == 0 ? p.initial : bound == 1 ? p.lower : p.upper));
        (void)load_scene(opt->scene, o);
      }
    } catch (const SceneError& e) {
      fmt::print(stderr, "rockdem: {}\n", e.format());
      throw CLI::RuntimeError(2);
    } catch (const std::invalid_argument& e) {
      fmt::print(stderr, "rockdem: {}\n", e.what());
      throw CLI::RuntimeError(2);
    }
    std::filesystem::create_directories(opt->out);
    int k = 0;
    measure::MacroModel model = [&](const std::vector<double>& values) {
      std::vector<std::string> o = opt->overrides;
      for (const auto& s : overrides_for(params, values)) o.push_back(s);
      RunOptions ro;
      ro.out_dir = fmt::format("{}/eval_{:03d}", opt->out, k++);
      ro.threads = opt->threads;
      ro.log = nullptr;
      measure::MacroProperties m;
      try {
        Scene sc = load_scene(opt->scene, o);
        sc.output.xdmf = false;
        sc.output.figures = false;
        sc.output.snapshot_interval = 1e9;
        const RunResult r = run_compression_test(sc, ro);
        const auto& j = r.summary.json()["results"];
        m.ok = r.completed && j["youngs_modulus_Pa"].is_number() && j["ucs_Pa"].is_number();
        if (m.ok) {
          m.youngs_modulus = j["youngs_modulus_Pa"].get<double>();
          m.ucs = j["ucs_Pa"].get<double>();
        }
      } catch (const SceneError& e) {  // nothing may escape into GSL's C code
        fmt::print(stderr, "rockdem: evaluation {} failed: {}\n", k - 1, e.format());
        m.ok = false;
      } catch (const std::exception& e) {
        fmt::print(stderr, "rockdem: evaluation {} failed: {}\n", k - 1, e.what());
        m.ok = false;
      }
      std::string vals;
      for (const auto& s : overrides_for(params, values)) vals += " " + s;
      fmt::print("calibrate: eval {:3d}:{}  E {:.2f} GPa  UCS {:.1f} MPa  misfit {:.3e}\n", k - 1, vals,
                  m.youngs_modulus / 1e9, m.ucs / 1e6, measure::calibration_misfit(m, {opt->target_e, opt->target_ucs}));
      std::fflush(stdout);
      return m;
    };
    const measure::CalibrationResult r = measure::calibrate(params, {opt->target_e, opt->target_ucs}, model, opt->settings);

    nlohmann::json j;
    j["scene"] = opt->scene;
    j["fixed_overrides"] = opt->overrides;
    j["targets"] = {{"youngs_modulus_Pa", opt->target_e}, {"ucs_Pa", opt->target_ucs}};
    j["method"] = "GSL nmsimplex2 over ln(parameters); misfit ln^2(E/E*) + ln^2(UCS/UCS*)";
    j["settings"] = {{"max_evaluations", opt->settings.max_evaluations}, {"tolerance", opt->settings.tolerance},
                     {"initial_step", opt->settings.initial_step}};
    for (const auto& p : params) j["parameters"].push_back({{"key", p.key}, {"initial", p.initial}, {"lower", p.lower}, {"upper", p.upper}});
    for (std::size_t i = 0; i < r.history.size(); ++i) {
      const auto& e = r.history[i];
      j["evaluations"].push_back({{"index", i}, {"values", e.values}, {"youngs_modulus_Pa", e.result.youngs_modulus},
                                  {"ucs_Pa", e.result.ucs}, {"ok", e.result.ok}, {"misfit", e.misfit}, {"wall_s", e.wall_s}});
    }
    j["best"] = {{"values", r.best}, {"overrides", overrides_for(params, r.best)},
                 {"youngs_modulus_Pa", r.best_result.youngs_modulus}, {"ucs_Pa", r.best_result.ucs}, {"misfit", r.best_misfit}};
    j["converged"] = r.converged;
    j["stop_reason"] = r.stop_reason;
    write_file_atomically(opt->out + "/calibration.json", j.dump(2) + "\n");
    std::string best;
    for (const auto& s : overrides_for(params, r.best)) best += " --set " + s;
    fmt::print("calibrate: {} after {} evaluations ({}); best:{}  E {:.2f} GPa  UCS {:.1f} MPa\n",
               r.converged ? "converged" : "NOT converged", r.history.size(), r.stop_reason, best,
               r.best_result.youngs_modulus / 1e9, r.best_result.ucs / 1e6);
    if (!r.converged) throw CLI::RuntimeError(1);
  });
}

}  // namespace rockdem::app
