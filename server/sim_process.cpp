#include "server/sim_process.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string_view>

namespace situate::server {

namespace {

std::string how_it_ended(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + " (" +
           ::strsignal(WTERMSIG(status)) + ")";
  return "ended (status " + std::to_string(status) + ")";
}

}  // namespace

SimProcess::SimProcess(SimProcessOptions options,
                       std::function<void(const SimProcessEvent&)> on_event)
    : options_(std::move(options)), on_event_(std::move(on_event)) {}

SimProcess::~SimProcess() {
  stop();
}

std::string SimProcess::find_program() {
  if (const char* p = std::getenv("SITUATE_SIM"); p && *p) return p;
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "situate-sim";
  return (exe.parent_path() / "situate-sim").string();
}

Result<pid_t> SimProcess::start() {
  std::unique_lock lk(mu_);
  if (thread_.joinable()) return pid_;
  auto pid = spawn_locked();
  if (!pid) return pid.error();
  lk.unlock();
  if (on_event_) on_event_({"started", "situate-sim started on " + options_.world, *pid});
  thread_ = std::thread([this] { supervise(); });
  return pid;
}

// fork + exec, with a close-on-exec pipe that carries errno back when exec fails. The child
// does only async-signal-safe things between fork and exec (the server has threads).
Result<pid_t> SimProcess::spawn_locked() {
  std::vector<std::string> args = {options_.program, "--world", options_.world};
  if (!options_.shared_truth.empty()) {
    args.emplace_back("--shared-truth");
    args.push_back(options_.shared_truth);
  }
  args.insert(args.end(), options_.args.begin(), options_.args.end());
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The environment, made before the fork (the child may only call async-signal-safe
  // functions): the server's, with the options' variables set over it.
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string_view entry(*e);
    const auto name = entry.substr(0, entry.find('='));
    const bool replaced = std::any_of(options_.environment.begin(), options_.environment.end(),
                                      [&](const auto& kv) { return kv.first == name; });
    if (!replaced) env.emplace_back(entry);
  }
  for (const auto& [name, value] : options_.environment) env.push_back(name + "=" + value);
  std::vector<char*> envp;
  envp.reserve(env.size() + 1);
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);

  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    return Error{"", "", std::string("cannot start situate-sim: pipe: ") + std::strerror(errno)};
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return Error{"", "", std::string("cannot start situate-sim: fork: ") + std::strerror(errno)};
  }
  if (pid == 0) {
    ::close(fds[0]);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(1);  // the server died before prctl took effect
    ::dup2(2, 1);                           // the server's stdout is for its own address line
    ::execve(argv[0], argv.data(), envp.data());
    const int err = errno;
    [[maybe_unused]] const auto n = ::write(fds[1], &err, sizeof err);
    ::_exit(127);
  }
  ::close(fds[1]);
  int err = 0;
  ssize_t n = 0;
  do {
    n = ::read(fds[0], &err, sizeof err);
  } while (n < 0 && errno == EINTR);
  ::close(fds[0]);
  if (n > 0) {
    ::waitpid(pid, nullptr, 0);
    return Error{options_.program, "",
                 std::string("cannot run situate-sim: ") + std::strerror(err)};
  }
  pid_ = pid;
  return pid;
}

void SimProcess::supervise() {
  for (;;) {
    pid_t pid = 0;
    {
      std::lock_guard lk(mu_);
      pid = pid_;
    }
    int status = 0;
    if (pid > 0) {
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
    }
    std::unique_lock lk(mu_);
    pid_ = 0;
    cv_.notify_all();
    if (stopping_) return;
    const bool on_purpose = std::exchange(replacing_, false);
    if (!on_purpose) {
      lk.unlock();
      if (on_event_ && pid > 0) on_event_({"exited", "situate-sim " + how_it_ended(status), pid});
      lk.lock();
      if (cv_.wait_for(lk, options_.restart_delay, [&] { return stopping_; })) return;
      ++restarts_;
      replacing_ = false;  // a reset during the delay only changed the world of this start
    }
    auto started = spawn_locked();
    lk.unlock();
    if (!on_event_) continue;
    if (started)
      on_event_(
          {"started",
           (on_purpose ? "situate-sim started on " : "situate-sim restarted on ") + options_.world,
           *started});
    else
      on_event_({"exited", started.error().str() + "; trying again", 0});
  }
}

void SimProcess::terminate(pid_t pid) {
  if (pid <= 0) return;
  ::kill(pid, SIGTERM);
  std::unique_lock lk(mu_);
  if (!cv_.wait_for(lk, options_.stop_grace, [&] { return pid_ != pid; })) ::kill(pid, SIGKILL);
}

void SimProcess::restart_with_world(const std::string& world, const std::string& shared_truth) {
  pid_t pid = 0;
  {
    std::lock_guard lk(mu_);
    options_.world = world;
    if (!shared_truth.empty()) options_.shared_truth = shared_truth;
    if (stopping_ || !thread_.joinable()) return;
    replacing_ = true;
    pid = pid_;
  }
  terminate(pid);
}

void SimProcess::stop() {
  pid_t pid = 0;
  {
    std::lock_guard lk(mu_);
    if (stopping_) return;
    stopping_ = true;
    pid = pid_;
  }
  cv_.notify_all();
  terminate(pid);
  if (thread_.joinable()) thread_.join();
}

pid_t SimProcess::pid() const {
  std::lock_guard lk(mu_);
  return pid_;
}

int SimProcess::restarts() const {
  std::lock_guard lk(mu_);
  return restarts_;
}

}  // namespace situate::server
