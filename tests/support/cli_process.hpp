#pragma once
// The holotrack CLI (HOLOTRACK_CLI_PATH) as a child process for the end-to-end tests: a private temporary
// directory to run it in, its exit code and output, and the files it writes read back.
#include <filesystem>
#include <string>

namespace holotrack::test {

// Exit code (-1 when the process did not exit normally), standard output and standard error.
struct ProcessResult {
  int code = -1;
  std::string out, err;
};

// The whole file as bytes ("" when it cannot be read).
std::string read_file(const std::filesystem::path& path);

// `command` run by the shell in cwd, its output captured in cwd/stdout.txt and cwd/stderr.txt.
ProcessResult run_shell(const std::filesystem::path& cwd, const std::string& command);

// The CLI run in cwd with `args` (shell words), as run_shell.
ProcessResult run_cli(const std::filesystem::path& cwd, const std::string& args);

// A directory of its own under the system's temporary directory (prefix, process id, a counter), removed with
// its files when the object goes.
class TempDirectory {
 public:
  explicit TempDirectory(const std::string& prefix = "holotrack_test");
  ~TempDirectory();
  TempDirectory(const TempDirectory&) = delete;
  TempDirectory& operator=(const TempDirectory&) = delete;

  const std::filesystem::path& root() const { return root_; }
  std::string path(const std::string& name) const { return (root_ / name).string(); }
  // Writes text to the file `name` in the directory; returns its path.
  std::string write(const std::string& name, const std::string& text) const;

 private:
  std::filesystem::path root_;
};

}  // namespace holotrack::test
