// JSON, CSV and text outputs of rockfem: see summary.h.
#include "summary.h"

#include <fmt/core.h>
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace rockfem {

namespace {

// A number as JSON: shortest round-trip form, null for NaN or infinity (JSON has neither).
std::string number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "null"; }

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string parameters_json(const FemScene& s, const std::string& indent) {
  const auto cells = s.resolved_base_cells();
  std::string out = "{\n";
  auto add = [&](const std::string& key, const std::string& value, bool last = false) {
    out += fmt::format("{}  {}: {}{}\n", indent, quoted(key), value, last ? "" : ",");
  };
  add("scene", quoted(s.source));
  add("length_m", number(s.length));
  add("width_m", number(s.width));
  add("height_m", number(s.height));
  add("platen_displacement_m", number(s.platen_displacement));
  add("axial_strain", number(s.axial_strain()));
  add("material", quoted(to_string(s.material)));
  add("youngs_modulus_Pa", number(s.youngs_modulus));
  add("poisson_ratio", number(s.poisson_ratio));
  add("c11_Pa", number(s.c11));
  add("c12_Pa", number(s.c12));
  add("c44_Pa", number(s.c44));
  add("platen", quoted(to_string(s.platen)));
  add("degree", fmt::format("{}", s.degree));
  add("refinement", fmt::format("{}", s.refinement));
  add("base_cells", fmt::format("[{}, {}, {}]", cells[0], cells[1], cells[2]));
  add("grading", number(s.grading));
  add("solver_tolerance", number(s.solver_tolerance), true);
  return out + indent + "}";
}

std::string results_fields(const PrismResults& r, const std::string& indent) {
  std::string out;
  auto add = [&](const std::string& key, const std::string& value) {
    out += fmt::format("{}{}: {},\n", indent, quoted(key), value);
  };
  add("dofs", fmt::format("{}", r.n_dofs));
  add("cells", fmt::format("{}", r.n_cells));
  add("ranks", fmt::format("{}", r.n_ranks));
  add("solver_iterations", fmt::format("{}", r.solver_iterations));
  add("solver_relative_residual", number(r.solver_residual));
  add("reaction_force_N", number(r.reaction_force_N));
  add("reaction_force_bottom_N", number(r.reaction_force_bottom_N));
  add("reaction_force_traction_N", number(r.reaction_force_traction_N));
  add("apparent_modulus_Pa", number(r.apparent_modulus_Pa));
  add("apparent_modulus_traction_Pa", number(r.apparent_modulus_traction_Pa));
  add("axial_strain", number(r.axial_strain));
  add("lateral_strain", number(r.lateral_strain));
  add("lateral_strain_x", number(r.lateral_strain_x));
  add("lateral_strain_y", number(r.lateral_strain_y));
  add("apparent_poisson_ratio", number(r.apparent_poisson_ratio));
  add("exact_reaction_force_N", number(r.exact_reaction_force_N));
  add("exact_field_max_error_m", number(r.exact_field_max_error_m));
  add("setup_s", number(r.setup_s));
  add("assemble_s", number(r.assemble_s));
  add("solve_s", number(r.solve_s));
  add("postprocess_s", number(r.postprocess_s));
  add("wall_s", number(r.wall_s));
  return out;
}

}  // namespace

std::string summary_json(const FemScene& scene, const PrismResults& results) {
  std::string out = "{\n  \"program\": \"rockfem\",\n";
  out += results_fields(results, "  ");
  out += fmt::format("  \"points\": {},\n", results.point_displacements.size());
  out += fmt::format("  \"vtu\": {},\n", quoted(results.vtu_record));
  out += "  \"parameters\": " + parameters_json(scene, "  ") + "\n}\n";
  return out;
}

std::string convergence_json(const FemScene& scene, const ConvergenceStudy& study) {
  std::string out = "{\n  \"program\": \"rockfem convergence\",\n";
  out += fmt::format("  \"quantity\": {},\n", quoted(study.quantity));
  out += fmt::format("  \"reference_kind\": {},\n", quoted(study.reference_kind));
  out += fmt::format("  \"reference_value\": {},\n", number(study.reference_value));
  out += fmt::format("  \"observed_order\": {},\n", number(study.observed_order));
  out += "  \"rows\": [\n";
  for (std::size_t i = 0; i < study.rows.size(); ++i) {
    const ConvergenceRow& row = study.rows[i];
    out += "    {\n";
    out += fmt::format("      \"refinement\": {},\n      \"value\": {},\n      \"error\": {},\n", row.refinement,
                       number(row.value), number(row.error));
    out += fmt::format("      \"relative_error\": {},\n      \"observed_order\": {},\n", number(row.relative_error),
                       number(row.observed_order));
    std::string fields = results_fields(row.results, "      ");
    fields.erase(fields.size() - 2);  // the last ",\n"
    out += fields + "\n    }" + (i + 1 < study.rows.size() ? ",\n" : "\n");
  }
  out += "  ],\n  \"parameters\": " + parameters_json(scene, "  ") + "\n}\n";
  return out;
}

std::string convergence_csv(const ConvergenceStudy& study) {
  std::string out = fmt::format(
      "refinement,cells,dofs,{},error,relative_error,observed_order,reaction_force_N,reaction_force_traction_N,"
      "lateral_strain,solver_iterations,wall_s\n",
      study.quantity);
  for (const ConvergenceRow& row : study.rows)
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", row.refinement, row.n_cells, row.n_dofs,
                       number(row.value), number(row.error), number(row.relative_error),
                       std::isfinite(row.observed_order) ? number(row.observed_order) : "",
                       number(row.results.reaction_force_N), number(row.results.reaction_force_traction_N),
                       number(row.results.lateral_strain), row.solver_iterations, number(row.wall_s));
  return out;
}

std::string points_table(const std::vector<std::array<double, 3>>& points, const PrismResults& results) {
  std::string out = "# x_m y_m z_m ux_m uy_m uz_m\n";
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto& p = points[k];
    const auto& u = results.point_displacements[k];
    out += fmt::format("{} {} {} {} {} {}\n", p[0], p[1], p[2], u[0], u[1], u[2]);
  }
  return out;
}

void write_text_file(const std::string& path, const std::string& text) {
  const std::filesystem::path target(path);
  if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path());
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary);
    out << text;
    if (!out.flush()) throw std::runtime_error(fmt::format("cannot write {}", temporary));
  }
  std::filesystem::rename(temporary, target);
}

}  // namespace rockfem
