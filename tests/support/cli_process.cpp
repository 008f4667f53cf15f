#include "support/cli_process.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <system_error>

namespace holotrack::test {

namespace fs = std::filesystem;

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

ProcessResult run_shell(const fs::path& cwd, const std::string& command) {
  const fs::path out = cwd / "stdout.txt", err = cwd / "stderr.txt";
  const std::string line =
      "cd '" + cwd.string() + "' && " + command + " > '" + out.string() + "' 2> '" + err.string() + "'";
  const int status = std::system(line.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(out), read_file(err)};
}

ProcessResult run_cli(const fs::path& cwd, const std::string& args) {
  return run_shell(cwd, std::string("'") + HOLOTRACK_CLI_PATH + "' " + args);
}

TempDirectory::TempDirectory(const std::string& prefix) {
  static int count = 0;
  root_ = fs::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()) + "_" + std::to_string(++count));
  fs::remove_all(root_);
  fs::create_directories(root_);
}

TempDirectory::~TempDirectory() {
  std::error_code ec;
  fs::remove_all(root_, ec);
}

std::string TempDirectory::write(const std::string& name, const std::string& text) const {
  const fs::path file = root_ / name;
  std::ofstream(file) << text;
  return file.string();
}

}  // namespace holotrack::test
