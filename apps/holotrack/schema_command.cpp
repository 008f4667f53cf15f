// holotrack schema: the scenario schema's tables, generated from the settings' field tables (docs/scenario.md).
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "holotrack/error.hpp"
#include "holotrack/io/csv_log.hpp"
#include "holotrack/io/schema_markdown.hpp"

namespace holotrack::cli {
namespace {

struct SchemaOptions {
  bool markdown = false;
  std::string update;
};

void run_schema(const SchemaOptions& o) {
  if (!o.update.empty()) {
    std::ifstream in(o.update);
    if (!in) throw Error({o.update, 0, ""}, "cannot read the file");
    std::stringstream text;
    text << in.rdbuf();
    io::write_file_atomically(o.update, io::with_schema_tables(text.str(), o.update));
    return;
  }
  for (const auto& name : io::schema_table_names())
    std::cout << "<!-- schema:" << name << " -->\n" << io::schema_table(name) << "<!-- /schema -->\n\n";
}

}  // namespace

void add_schema_command(CLI::App& app) {
  auto o = std::make_shared<SchemaOptions>();
  CLI::App* schema = app.add_subcommand("schema", "The scenario schema's tables, from the settings' field tables");
  schema->add_flag("--markdown", o->markdown, "print every table as Markdown, between its marker comments (default)");
  schema->add_option("--update", o->update, "rewrite the tables between the markers of FILE (docs/scenario.md)")
      ->type_name("FILE");
  schema->callback([o] { run_schema(*o); });
}

}  // namespace holotrack::cli
