// rockdem schema: every scene key with its type, unit, range, default and description.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <memory>
#include <string>

#include "io/schema.h"

namespace rockdem::app {

void add_schema_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("schema", "Print every scene key: type, unit, range, default, description");
  auto format = std::make_shared<std::string>("text");
  cmd->add_option("--format", *format, "text or markdown (the source of docs/scene-reference.md)")
      ->check(CLI::IsMember({"text", "markdown"}));
  cmd->callback([format] { fmt::print("{}", *format == "markdown" ? schema_markdown() : schema_text()); });
}

}  // namespace rockdem::app
