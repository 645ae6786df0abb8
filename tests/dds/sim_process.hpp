#pragma once
// situate-sim as a child process of a DDS test, as the server runs it: the paper's world and
// domain, instant moves, a partition and a DDS domain of the test's choosing. Killed (SIGKILL)
// when the object goes out of scope. Shared by the two-process tests (dds_process_test.cpp)
// and the secure link's (secure_link_test.cpp).
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/paths.hpp"

extern char** environ;

namespace situate::dds::testing {

struct SimProcessOptions {
  std::vector<std::string> extra;  // more flags (the last of a repeated flag wins)
  std::vector<std::string> env;    // NAME=value, set or replaced in the child's environment
  std::string stderr_file;         // "" keeps the test's stderr
};

class SimProcess {
 public:
  SimProcess(std::uint32_t dds_domain, const std::string& partition, SimProcessOptions o = {}) {
    std::vector<std::string> args = {
        situate::testing::bin_path("situate-sim"),
        "--world",
        situate::testing::source_path("robot/sim/worlds/paper.json"),
        "--domain",
        situate::testing::source_path("inference/domains/supermarket/domain.json"),
        "--dds-domain",
        std::to_string(dds_domain),
        "--partition",
        partition,
        "--time-scale",  // moves at once unless a test gives its own scale (the last flag wins)
        "0"};
    args.insert(args.end(), o.extra.begin(), o.extra.end());
    // The environment, built before fork: the child only execs (the test has threads).
    std::vector<std::string> env = o.env;
    for (char** e = environ; *e; ++e) {
      const char* eq = std::strchr(*e, '=');
      const std::string name(*e, eq ? static_cast<std::size_t>(eq - *e) : std::strlen(*e));
      bool replaced = false;
      for (const auto& mine : o.env) replaced |= mine.rfind(name + "=", 0) == 0;
      if (!replaced) env.emplace_back(*e);
    }
    std::vector<char*> argv, envp;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    for (auto& e : env) envp.push_back(e.data());
    envp.push_back(nullptr);
    const int err_fd = o.stderr_file.empty()
                           ? -1
                           : ::open(o.stderr_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_ = ::fork();
    if (pid_ == 0) {
      if (err_fd >= 0) ::dup2(err_fd, 2);
      ::execve(argv[0], argv.data(), envp.data());
      ::_exit(127);
    }
    if (err_fd >= 0) ::close(err_fd);
  }
  ~SimProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  SimProcess(const SimProcess&) = delete;
  SimProcess& operator=(const SimProcess&) = delete;

  // Sends `sig` and reaps the process; returns its wait status.
  int stop(int sig) {
    int status = 0;
    ::kill(pid_, sig);
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }
  pid_t pid() const { return pid_; }
  // Waits (bounded) for the process to end by itself; its wait status, or -1 when it runs on.
  int wait_exit(std::chrono::milliseconds bound) {
    const auto until = std::chrono::steady_clock::now() + bound;
    while (std::chrono::steady_clock::now() < until) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return status;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
};

}  // namespace situate::dds::testing
