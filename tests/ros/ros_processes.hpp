#pragma once
// Child processes for the loop test: a ROS master and the nodes, on loopback, each with its output in a file.
#include <sys/types.h>

#include <string>
#include <vector>

namespace holotrack::test {

// A TCP port on 127.0.0.1 that was free a moment ago (bound to port 0, read back, closed).
int free_loopback_port();

class ChildProcess {
 public:
  // Starts argv[0] (searched on PATH) with stdout and stderr into output_path. Throws std::runtime_error.
  ChildProcess(const std::vector<std::string>& argv, const std::string& output_path);
  ~ChildProcess();  // SIGKILL if still running
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Waits up to timeout_s for the process to end; true when it did (exit_code() then holds its code,
  // 128 + signal when a signal ended it).
  bool wait(double timeout_s);
  // SIGINT (what ROS nodes and rosmaster shut down cleanly on), then wait(timeout_s); SIGKILL if that fails.
  bool interrupt(double timeout_s);
  bool running() const { return running_; }
  int exit_code() const { return exit_code_; }
  const std::string& output_path() const { return output_path_; }
  std::string output() const;

 private:
  pid_t pid_ = -1;
  bool running_ = false;
  int exit_code_ = -1;
  std::string output_path_;
};

}  // namespace holotrack::test
