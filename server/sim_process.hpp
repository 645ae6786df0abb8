#pragma once
// situate-sim as the server's child process (docs/contract.md: `--robot sim`). The server talks to
// it over DDS exactly as to the real robot; this class only owns the process: it starts it,
// restarts it when it dies (after `restart_delay`, so a crash loop does not spin), restarts
// it on request with another world (the operator's reset), and stops it with SIGTERM, then
// SIGKILL after `stop_grace`. The child gets SIGTERM when the server dies, however it dies
// (PR_SET_PDEATHSIG), so a killed server leaves no simulator behind.
//
// Every start, exit and restart is told to `on_event` (from the supervising thread).
#include <sys/types.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "inference/result.hpp"

namespace situate::server {

struct SimProcessOptions {
  std::string program;            // the situate-sim executable
  std::vector<std::string> args;  // without --world
  std::string world;              // --world FILE
  std::string shared_truth;       // --shared-truth FILE, for a fleet's robot ("": none)
  // Variables set in the child's environment, over the server's own (the rest it inherits).
  std::vector<std::pair<std::string, std::string>> environment;
  std::chrono::milliseconds restart_delay{1000};
  std::chrono::milliseconds stop_grace{3000};
};

// What happened to the process: "started", "exited" (with how), "restarting".
struct SimProcessEvent {
  std::string what;
  std::string detail;
  pid_t pid = 0;
};

class SimProcess {
 public:
  SimProcess(SimProcessOptions options, std::function<void(const SimProcessEvent&)> on_event);
  ~SimProcess();  // stop()
  SimProcess(const SimProcess&) = delete;
  SimProcess& operator=(const SimProcess&) = delete;

  // Starts the child and the supervising thread. An error when the program cannot be run.
  Result<pid_t> start();
  // Stops the child (SIGTERM, SIGKILL after stop_grace) for good and joins the thread.
  void stop();
  // Replaces the child with one on `world` (SIGTERM, then a new start at once); a fleet's
  // robot in the truth `shared_truth` from then on ("": as before).
  void restart_with_world(const std::string& world, const std::string& shared_truth = "");

  pid_t pid() const;
  int restarts() const;

  // Finds situate-sim: $SITUATE_SIM when set, else beside this executable.
  static std::string find_program();

 private:
  Result<pid_t> spawn_locked();
  void supervise();
  void terminate(pid_t pid);

  SimProcessOptions options_;
  std::function<void(const SimProcessEvent&)> on_event_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  pid_t pid_ = 0;
  int restarts_ = 0;
  bool stopping_ = false;
  bool replacing_ = false;  // the current child is being replaced on purpose
  std::thread thread_;
};

}  // namespace situate::server
