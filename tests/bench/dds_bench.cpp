// Round trip of one command and its result over Cyclone DDS on loopback, through DdsRobot:
// write the command, the robot executes it, write the result, the commander takes it.
//   two_process: situate-sim as a child process (what the server runs), domain 73
//   in_process:  SimNode in this process (a second participant), domain 74
// Compare with Cyclone's own ddsperf ping/pong on the same machine (BENCHMARKS.md).
#include <benchmark/benchmark.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "robot/dds/dds_robot.hpp"
#include "robot/dds/loopback.hpp"
#include "robot/dds/sim_node.hpp"
#include "robot/sim/world.hpp"
#include "schemas/domain_io.hpp"

namespace {

using namespace situate;
using namespace std::chrono_literals;

std::string src(const std::string& rel) {
  return std::string(SITUATE_SOURCE_DIR) + "/" + rel;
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

dds::DdsRobot& two_process_robot() {
  static Child child;
  static std::unique_ptr<dds::DdsRobot> robot;
  if (!robot) {
    dds::ensure_loopback_config();
    const std::string partition = "bench-" + std::to_string(::getpid());
    std::vector<std::string> args = {std::string(SITUATE_BIN_DIR) + "/situate-sim",
                                     "--world",
                                     src("robot/sim/worlds/paper.json"),
                                     "--dds-domain",
                                     "73",
                                     "--partition",
                                     partition,
                                     "--time-scale",  // the round trip, not the travel time
                                     "0"};
    child.pid = ::fork();
    if (child.pid == 0) {
      std::vector<char*> argv;
      argv.reserve(args.size() + 1);
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    dds::DdsRobotOptions o;
    o.domain = 73;
    o.partition = partition;
    robot = std::make_unique<dds::DdsRobot>(o);
    if (!robot->wait_for_robot(15s)) throw std::runtime_error("situate-sim did not appear");
  }
  return *robot;
}

struct InProcess {
  Domain domain;
  sim::SimWorld world;
  dds::SimNode node;
  dds::DdsRobot robot;
  static Domain load() {
    auto d = load_domain_file(src("inference/domains/supermarket/domain.json"));
    if (!d) throw std::runtime_error(d.error().str());
    return std::move(d).value();
  }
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
void BM_InProcess_Move(benchmark::State& s) {
  alternate_moves(s, in_process().robot);
}

BENCHMARK(BM_TwoProcess_Move)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_TwoProcess_Face)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_InProcess_Move)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
