// `holotrack study STUDY.yaml [--out DIR] [--jobs N] [--scheduler ADDRESS] [--resume]`: a robustness study
// (docs/study.md). Without --scheduler the chunks run on N local threads; with it the Python package runs them on
// the Dask cluster at ADDRESS (python/holotrack/study.py, the interpreter CMake found). Either way each finished
// chunk is written to DIR/chunks/ atomically, DIR/runs.csv and DIR/summary.csv are assembled from the chunks, and
// DIR/report.html is drawn (scripts/report/study_report.py) unless --no-report.
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "cli_error.hpp"
#include "commands.hpp"
#include "holotrack/error.hpp"
#include "holotrack/io/study_file.hpp"
#include "holotrack/io/study_outputs.hpp"
#include "interrupt.hpp"
#include "report_command.hpp"

extern char** environ;

namespace holotrack::cli {
namespace {

namespace fs = std::filesystem;

struct StudyOptions {
  std::string study;
  std::string out;
  int jobs = 0;
  std::string scheduler;
  bool resume = false;
  bool no_report = false;
};

// Runs argv (stdout and stderr passed through); its exit code, or -1 when it could not start or was killed.
int spawn_and_wait(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  pid_t pid = 0;
  if (::posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// DIR/report.html: scripts/report/study_report.py beside the run and sweep report script.
void study_report(const std::string& dir) {
  const char* own = std::getenv("HOLOTRACK_PYTHON");
  const std::string python = own != nullptr && *own != '\0' ? own : "/usr/bin/python3";
  const std::string script = (fs::path(report_script_path()).parent_path() / "study_report.py").string();
  if (spawn_and_wait({python, script, dir}) != 0)
    warn("no report.html written by " + script + " (runs.csv and summary.csv are complete)");
}

// The chunks not yet on disk, on `threads` threads; stops starting chunks on SIGINT/SIGTERM.
void run_local(const analysis::Study& study, const std::string& dir, int threads) {
  const std::vector<bool> done = io::completed_chunks(study, dir);
  std::vector<std::size_t> todo;
  for (std::size_t k = 0; k < done.size(); ++k)
    if (!done[k]) todo.push_back(k);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex mutex;
  auto worker = [&] {
    while (!failed.load() && !interrupted()) {
      const std::size_t i = next.fetch_add(1);
      if (i >= todo.size()) return;
      try {
        io::write_chunk(dir, todo[i], analysis::run_study_chunk(study, todo[i]));
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!error) error = std::current_exception();
        failed.store(true);
      }
    }
  };
  const int workers = std::clamp(threads, 1, std::max(1, static_cast<int>(todo.size())));
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

// python3 -m holotrack.study STUDY --out DIR --scheduler ADDRESS, with the build's package on PYTHONPATH.
void run_on_scheduler(const StudyOptions& o, const std::string& dir) {
#if defined(HOLOTRACK_STUDY_PYTHON) && defined(HOLOTRACK_STUDY_PYTHONPATH)
  const char* own = std::getenv("HOLOTRACK_PYTHON");
  const std::string python = own != nullptr && *own != '\0' ? own : HOLOTRACK_STUDY_PYTHON;
  const char* path = std::getenv("PYTHONPATH");
  const std::string pythonpath =
      std::string(HOLOTRACK_STUDY_PYTHONPATH) + (path != nullptr && *path != '\0' ? ":" + std::string(path) : "");
  ::setenv("PYTHONPATH", pythonpath.c_str(), 1);
  if (spawn_and_wait({python, "-m", "holotrack.study", o.study, "--out", dir, "--scheduler", o.scheduler}) != 0)
    throw Error({"", 0, "--scheduler"}, "the Dask client (" + python +
                                            " -m holotrack.study) failed; chunks it "
                                            "finished are kept in " +
                                            dir + "/chunks (rerun with --resume)");
#else
  (void)o;
  (void)dir;
  throw Error({"", 0, "--scheduler"},
              "expected a build with the Python module (HOLOTRACK_BUILD_PYTHON=ON), got one "
              "without it");
#endif
}

void print_summary(const std::vector<io::PointSummary>& summary) {
  std::printf("%-10s %6s %26s %26s %8s %8s %7s %9s\n", "variant", "alpha", "W_b mean [95 %]", "W_r mean [95 %]",
              "p_strict", "p_thesis", "pareto", "stability");
  for (const auto& s : summary) {
    char wb[64], wr[64];
    std::snprintf(wb, sizeof wb, "%.5f [%.5f, %.5f]", s.stats[0].mean, s.stats[0].lo, s.stats[0].hi);
    std::snprintf(wr, sizeof wr, "%.3f [%.3f, %.3f]", s.stats[1].mean, s.stats[1].lo, s.stats[1].hi);
    std::printf("%-10s %6g %26s %26s %8.2f %8.2f %7s %9.3f\n", s.variant.c_str(), s.alpha, wb, wr, s.p_feasible_strict,
                s.p_feasible_thesis, s.pareto ? "yes" : "", s.stability);
  }
}

void study_command(const StudyOptions& o) {
  const analysis::Study study = io::load_study(o.study);
  for (const auto& s : study.scenarios)
    for (const auto& w : s.warnings) warn(s.source + ": " + w);
  const std::string dir = o.out.empty() ? (fs::path("out") / fs::path(o.study).stem()).string() : o.out;
  std::error_code ec;
  if (!o.resume) fs::remove_all(fs::path(dir) / "chunks", ec);
  if (o.scheduler.empty()) {
    const int threads = o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    run_local(study, dir, threads);
    if (interrupted()) {
      std::size_t done = 0;
      for (const bool d : io::completed_chunks(study, dir)) done += d ? 1 : 0;
      std::printf("partial: %zu of %zu chunks in %s/chunks; holotrack study --resume continues\n", done, study.chunks(),
                  dir.c_str());
      exit_if_interrupted();
    }
  } else {
    run_on_scheduler(o, dir);
  }
  const auto summary = io::assemble_study(study, dir);
  std::printf("study %s: %zu grid points x %d seeds = %zu runs (method %s)\n", o.study.c_str(), study.points(),
              study.seeds, study.runs(), study.method.c_str());
  print_summary(summary);
  std::printf("wrote %s/runs.csv and %s/summary.csv\n", dir.c_str(), dir.c_str());
  if (!o.no_report) study_report(dir);
}

}  // namespace

void add_study_command(CLI::App& app) {
  auto o = std::make_shared<StudyOptions>();
  CLI::App* study = app.add_subcommand(
      "study", "A robustness study: grid x seeds of plant draws, runs.csv and summary.csv (docs/study.md)");
  study->add_option("study", o->study, "study file (docs/study.md)")->required()->type_name("STUDY.yaml");
  study->add_option("--out", o->out, "output directory (default out/<study file name>)")->type_name("DIR");
  study->add_option("--jobs", o->jobs, "local worker threads (default: the hardware's); results do not depend on it")
      ->check(CLI::PositiveNumber)
      ->type_name("N");
  study
      ->add_option("--scheduler", o->scheduler,
                   "run the chunks on the Dask cluster at this address (tcp://host:port) through the Python package")
      ->type_name("ADDRESS");
  study->add_flag("--no-report", o->no_report, "do not draw DIR/report.html (scripts/report/study_report.py DIR)");
  study->add_flag("--resume", o->resume, "keep the complete chunks of DIR/chunks and run only the others");
  study->callback([o] { study_command(*o); });
}

}  // namespace holotrack::cli
