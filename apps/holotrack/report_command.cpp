// `holotrack report DIR [--band-mm B] [--figures]`: regenerates DIR/report.html (and with --figures DIR/figures/)
// from the files that `run` and `sweep` wrote there; `run` and `sweep` call the same code when they finish (unless
// --no-report), without the figures.
#include "report_command.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <vector>

#include "cli_error.hpp"
#include "commands.hpp"
#include "holotrack/error.hpp"

extern char** environ;

namespace holotrack::cli {
namespace {

namespace fs = std::filesystem;

// The script's exit codes (scripts/report/holotrack_report.py).
constexpr int kScriptInputError = 2;
constexpr int kScriptMissingLibrary = 3;

std::string environment(const char* name) {
  const char* value = std::getenv(name);
  return value == nullptr ? std::string() : std::string(value);
}

std::string python_interpreter() {
  std::string python = environment("HOLOTRACK_PYTHON");
  if (!python.empty()) return python;
  std::error_code ec;
  return fs::exists("/usr/bin/python3", ec) ? "/usr/bin/python3" : "python3";
}

// Runs argv with stderr captured; the exit code, or -1 with `problem` set when it could not start.
int spawn(const std::vector<std::string>& args, std::string& captured_stderr, std::string& problem) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) {
    problem = std::string("cannot create a pipe: ") + std::strerror(errno);
    return -1;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], 2);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[1]);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::fflush(stdout);  // the child's lines come after ours
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fds[1]);
  if (rc != 0) {
    ::close(pipe_fds[0]);
    problem = "cannot run " + args[0] + ": " + std::strerror(rc) + " (Debian: apt-get install python3 " +
              "python3-matplotlib python3-numpy, or set HOLOTRACK_PYTHON)";
    return -1;
  }
  char buffer[4096];
  for (ssize_t n; (n = ::read(pipe_fds[0], buffer, sizeof buffer)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    captured_stderr.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(pipe_fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  problem = args[0] + " was stopped by signal " + std::to_string(WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return -1;
}

// The script's own explanation: its last line "holotrack_report: <message>", without the prefix.
std::string script_message(const std::string& captured) {
  std::string text = captured;
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  const std::size_t line = text.rfind('\n');
  std::string last = line == std::string::npos ? text : text.substr(line + 1);
  const std::string prefix = "holotrack_report: ";
  if (last.rfind(prefix, 0) == 0) last = last.substr(prefix.size());
  return last;
}

fs::path executable_directory() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : self.parent_path();
}

}  // namespace

std::string report_script_path() {
  std::string script = environment("HOLOTRACK_REPORT_SCRIPT");
  if (!script.empty()) return script;
  const fs::path installed = executable_directory() / ".." / "share" / "holotrack" / "report" / "holotrack_report.py";
  std::error_code ec;
  if (!executable_directory().empty() && fs::exists(installed, ec)) return installed.lexically_normal().string();
  return HOLOTRACK_REPORT_SCRIPT;  // the source tree's, from CMake
}

namespace {

// The script on dir with these arguments after it.
ReportResult run_script(const std::string& dir, const std::vector<std::string>& arguments) {
  const std::string script = report_script_path();
  std::error_code ec;
  if (!fs::exists(script, ec))
    return {false, "the report script " + script + " does not exist (set HOLOTRACK_REPORT_SCRIPT)"};
  std::string captured, problem;
  std::vector<std::string> args{python_interpreter(), script, dir};
  args.insert(args.end(), arguments.begin(), arguments.end());
  const int code = spawn(args, captured, problem);
  if (code == 0) return {true, {}};
  if (code < 0) return {false, problem};
  std::string message = script_message(captured);
  if (message.empty()) message = "the report script exited with code " + std::to_string(code);
  if (code != kScriptInputError && code != kScriptMissingLibrary && captured.find("Traceback") != std::string::npos)
    message = "the report script failed: " + message;
  return {false, message};
}

}  // namespace

ReportResult write_report(const std::string& dir, double band_mm, bool figures) {
  char band[32];
  std::snprintf(band, sizeof band, "%.17g", band_mm);
  std::vector<std::string> arguments{"--band-mm", band};
  if (figures) arguments.emplace_back("--figures");
  return run_script(dir, arguments);
}

ReportResult write_view_page(const std::string& dir) { return run_script(dir, {"--view"}); }

void report_after_command(const std::string& dir) {
  const ReportResult r = write_report(dir);
  if (!r.written)
    warn("no report.html written: " + r.problem + " (the run's files are complete; `holotrack report " + dir +
         "` draws it later)");
}

void add_report_command(CLI::App& app) {
  struct Options {
    std::string dir;
    double band_mm = 5.0;
    bool figures = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* report = app.add_subcommand(
      "report", "A self-contained report.html (and with --figures PNG, SVG figures) from a run or sweep directory");
  report->add_option("dir", o->dir, "a directory written by holotrack run and/or sweep (docs/outputs.md)")
      ->required()
      ->type_name("DIR");
  report->add_option("--band-mm", o->band_mm, "half-width of the band around the tracking error (default 5 mm)")
      ->check(CLI::PositiveNumber)
      ->type_name("B");
  report->add_flag("--figures,--static", o->figures,
                   "also draw DIR/figures/*.png and *.svg with matplotlib and show them in the page");
  report->callback([o] {
    std::error_code ec;
    if (!fs::is_directory(o->dir, ec))
      throw Error({o->dir, 0, ""}, "expected a directory written by holotrack run or sweep, got none");
    const ReportResult r = write_report(o->dir, o->band_mm, o->figures);
    if (!r.written) throw Error({"", 0, ""}, "no report written: " + r.problem);
  });
}

}  // namespace holotrack::cli
