// `holotrack schema` as a user runs it: the printed tables are the library's (schema_table), and --update rewrites
// a file's stale tables between their markers, keeping the prose, and refuses a file with an unknown table.
#include <gtest/gtest.h>

#include "holotrack/io/schema_markdown.hpp"
#include "support/cli_process.hpp"

namespace holotrack {
namespace {

TEST(SchemaCommand, PrintsEveryTableBetweenItsMarkers) {
  test::TempDirectory dir;
  const test::ProcessResult r = test::run_cli(dir.root(), "schema --markdown");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const auto& name : io::schema_table_names())
    EXPECT_NE(r.out.find("<!-- schema:" + name + " -->\n" + io::schema_table(name) + "<!-- /schema -->\n"),
              std::string::npos)
        << name;
}

TEST(SchemaCommand, UpdateRewritesOnlyTheTables) {
  test::TempDirectory dir;
  const std::string path = dir.write("doc.md", "# Doc\n\n<!-- schema:kc -->\n| stale |\n<!-- /schema -->\n\nprose\n");
  const test::ProcessResult r = test::run_cli(dir.root(), "schema --update doc.md");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(test::read_file(path),
            "# Doc\n\n<!-- schema:kc -->\n" + io::schema_table("kc") + "<!-- /schema -->\n\nprose\n");
  dir.write("bad.md", "<!-- schema:nope -->\n<!-- /schema -->\n");
  const test::ProcessResult bad = test::run_cli(dir.root(), "schema --update bad.md");
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_NE(bad.err.find("bad.md:1: unknown schema table 'nope'"), std::string::npos) << bad.err;
  EXPECT_EQ(test::read_file(dir.path("bad.md")), "<!-- schema:nope -->\n<!-- /schema -->\n");  // left as it was
}

}  // namespace
}  // namespace holotrack
