// Round trip of one command and its result over Cyclone DDS on loopback, through DdsRobot:
// write the command, the robot executes it, write the result, the commander takes it.
//   two_process: situate-sim as a child process (what the server runs), domain 73
//   two_process_secure: the same over DDS Security (deploy/cyclonedds-loopback-secure.xml,
//                authenticated, access-controlled, encrypted; a test PKI), domain 75
//   two_process_ros2: the same on the ROS 2 profile (--dds-profile ros2: a navigation goal is
//                Nav2's NavigateToPose action, send_goal then get_result), domain 77
//   in_process:  SimNode in this process (a second participant), domain 74
// Compare with Cyclone's own ddsperf ping/pong on the same machine (BENCHMARKS.md).
#include <benchmark/benchmark.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "robot/dds/core/dds_robot.hpp"
#include "robot/dds/core/entity.hpp"
#include "robot/dds/core/loopback.hpp"
#include "robot/sim/sim_node.hpp"
#include "robot/sim/world.hpp"
#include "robot/specification.hpp"
#include "schemas/domain_io.hpp"

extern char** environ;

namespace {

using namespace situate;
using namespace std::chrono_literals;

std::string src(const std::string& rel) {
  return std::string(SITUATE_SOURCE_DIR) + "/" + rel;
}

Domain supermarket() {
  auto d = load_domain_file(src("inference/domains/supermarket/domain.json"));
  if (!d) throw std::runtime_error(d.error().str());
  return std::move(d).value();
}

struct Child {
  pid_t pid = -1;
  ~Child() {
    if (pid > 0) {
      ::kill(pid, SIGTERM);
      ::waitpid(pid, nullptr, 0);
    }
  }
};

void alternate_moves(benchmark::State& state, dds::DdsRobot& robot) {
  bool there = false;
  for (auto _ : state) {
    const auto r = robot.move(there ? "shelf1" : "shelf2");
    there = !there;
    if (!r.ok()) {
      state.SkipWithError(r.detail.c_str());
      break;
    }
  }
  state.SetItemsProcessed(state.iterations());
}

void faces(benchmark::State& state, dds::DdsRobot& robot) {
  for (auto _ : state) {
    const auto r = robot.face(Emotion::kHappy, 0.5);
    if (!r.ok()) {
      state.SkipWithError(r.detail.c_str());
      break;
    }
  }
  state.SetItemsProcessed(state.iterations());
}

// The secure link's test PKI (deploy/security/make-test-pki.sh), made on first use in a
// temporary directory and removed at exit.
struct Pki {
  std::string dir;
  Pki() {
    char tmpl[] = "/tmp/situate-bench-pki-XXXXXX";
    if (!::mkdtemp(tmpl)) throw std::runtime_error("mkdtemp failed");
    dir = std::string(tmpl) + "/pki";
    const std::string cmd =
        "bash " + src("deploy/security/make-test-pki.sh") + " " + dir + " >/dev/null";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("failed: " + cmd);
  }
  ~Pki() {
    std::error_code ec;
    std::filesystem::remove_all(std::filesystem::path(dir).parent_path(), ec);
  }
};
const Pki& pki() {
  static const Pki p;
  return p;
}

// situate-sim as a child process and DdsRobot in this one, over the plain loopback file or,
// secure, over deploy/cyclonedds-loopback-secure.xml with the robot's and the server's
// identities (this process's domain is created with that file, whatever CYCLONEDDS_URI says).
struct TwoProcess {
  Child child;
  std::optional<dds::DdsDomain> domain;
  std::unique_ptr<dds::DdsRobot> robot;

  TwoProcess(std::uint32_t dds_domain, bool secure, bool ros2 = false) {
    dds::ensure_loopback_config();
    const std::string partition = std::string(secure ? "bench-secure-"
                                              : ros2 ? "bench_ros2_"
                                                     : "bench-") +
                                  std::to_string(::getpid());
    std::vector<std::string> args = {std::string(SITUATE_BIN_DIR) + "/situate-sim",
                                     "--world",
                                     src("robot/sim/worlds/paper.json"),
                                     "--dds-domain",
                                     std::to_string(dds_domain),
                                     "--partition",
                                     partition,
                                     "--time-scale",  // the round trip, not the travel time
                                     "0",
                                     "--dds-profile",
                                     ros2 ? "ros2" : "situate"};
    const std::string secure_uri = "file://" + src("deploy/cyclonedds-loopback-secure.xml");
    std::vector<std::string> env;
    for (char** e = environ; *e; ++e) {
      const std::string var = *e;
      if (secure &&
          (var.rfind("CYCLONEDDS_URI=", 0) == 0 || var.rfind("SITUATE_DDS_SECURITY=", 0) == 0))
        continue;
      env.push_back(var);
    }
    if (secure) {
      env.push_back("CYCLONEDDS_URI=" + secure_uri);
      env.push_back("SITUATE_DDS_SECURITY=" + pki().dir + "/robot");
      ::setenv("SITUATE_DDS_SECURITY", (pki().dir + "/server").c_str(), 1);
      domain.emplace(dds_domain, secure_uri);
      ::unsetenv("SITUATE_DDS_SECURITY");
    }
    std::vector<char*> argv, envp;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    for (auto& e : env) envp.push_back(e.data());
    envp.push_back(nullptr);
    child.pid = ::fork();
    if (child.pid == 0) {
      ::execve(argv[0], argv.data(), envp.data());
      ::_exit(127);
    }
    dds::DdsRobotOptions o;
    o.domain = dds_domain;
    o.partition = partition;
    if (ros2) {
      o.profile = dds::DdsProfile::kRos2;
      o.places = place_poses(supermarket());  // a NavigateToPose goal is a pose
    }
    robot = std::make_unique<dds::DdsRobot>(o);
    if (!robot->wait_for_robot(30s)) throw std::runtime_error("situate-sim did not appear");
  }
};

dds::DdsRobot& two_process_robot() {
  static TwoProcess p(73, false);
  return *p.robot;
}
dds::DdsRobot& two_process_ros2_robot() {
  static TwoProcess p(77, false, true);
  return *p.robot;
}
dds::DdsRobot& two_process_secure_robot() {
  static TwoProcess p(75, true);
  return *p.robot;
}

struct InProcess {
  Domain domain;
  sim::SimWorld world;
  sim::SimNode node;
  dds::DdsRobot robot;
  static Domain load() { return supermarket(); }
  static sim::WorldSpec world_spec(const Domain& d) {
    auto w = sim::load_world_file(src("robot/sim/worlds/paper.json"), d);
    if (!w) throw std::runtime_error(w.error().str());
    return std::move(w).value();
  }
  static dds::DdsRobotOptions opts() {
    dds::DdsRobotOptions o;
    o.domain = 74;
    o.partition = "bench-in-" + std::to_string(::getpid());
    return o;
  }
  InProcess()
      : domain(load()),
        world(domain, world_spec(domain)),
        node(world, domain, 74, opts().partition),
        robot(opts()) {
    node.start();
    if (!robot.wait_for_robot(15s)) throw std::runtime_error("in-process node did not match");
  }
};

InProcess& in_process() {
  static InProcess p;
  return p;
}

void BM_TwoProcess_Move(benchmark::State& s) {
  alternate_moves(s, two_process_robot());
}
void BM_TwoProcess_Face(benchmark::State& s) {
  faces(s, two_process_robot());
}
void BM_TwoProcessRos2_Move(benchmark::State& s) {
  alternate_moves(s, two_process_ros2_robot());
}
void BM_TwoProcessSecure_Move(benchmark::State& s) {
  alternate_moves(s, two_process_secure_robot());
}
void BM_TwoProcessSecure_Face(benchmark::State& s) {
  faces(s, two_process_secure_robot());
}
void BM_InProcess_Move(benchmark::State& s) {
  alternate_moves(s, in_process().robot);
}

BENCHMARK(BM_TwoProcess_Move)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_TwoProcess_Face)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_TwoProcessRos2_Move)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_TwoProcessSecure_Move)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_TwoProcessSecure_Face)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_InProcess_Move)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
