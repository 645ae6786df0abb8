#pragma once
// The simulated world of robot/sim/world.hpp in the test's own process, given to the
// application as any robot is (AppSettings::robots, or outside_robot and outside_control): the
// robot port, its truth as a simulator tells it, and a reset that starts the world again from a
// file. The application's worker is the only thread that calls it once the application has started.
#include <atomic>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "robot/sim/world.hpp"
#include "server/application.hpp"
#include "server/setup.hpp"

namespace situate::server::testing {

class InProcessRobot final : public RobotPort, public OutsideRobot {
 public:
  // The domain of `domain_path` and the world of `world_path`; throws on a bad file.
  InProcessRobot(const std::string& domain_path, const std::string& task_path,
                 const std::string& world_path) {
    auto setup = load_setup(domain_path, task_path, world_path);
    if (!setup) throw std::runtime_error(setup.error().str());
    domain_ = std::make_unique<Domain>(std::move(setup->domain));
    world_ = std::make_unique<sim::SimWorld>(*domain_, std::move(setup->world));
  }
  // Robot `name` of a fleet in `truth`, which the fleet's other robots share.
  InProcessRobot(const std::string& domain_path, const std::string& task_path,
                 const std::string& world_path, std::shared_ptr<sim::TruthHost> truth,
                 const std::string& name) {
    auto setup = load_setup(domain_path, task_path, world_path);
    if (!setup) throw std::runtime_error(setup.error().str());
    domain_ = std::make_unique<Domain>(std::move(setup->domain));
    world_ =
        std::make_unique<sim::SimWorld>(*domain_, std::move(setup->world), std::move(truth), name);
  }

  sim::SimWorld& world() { return *world_; }

  // A robot whose link is lost: every command fails as a lost robot's does, and the link says
  // so (tests of failover). Any thread.
  void set_lost(bool lost) { lost_ = lost; }

  RobotResult move(const std::string& location) override {
    return lost_ ? gone() : world_->move(location);
  }
  SearchResult search(const std::string& item) override {
    if (!lost_) return world_->search(item);
    SearchResult r;
    r.failure = FailureKind::kRobotLost;
    r.detail = "robot lost";
    return r;
  }
  RobotResult grasp(const std::string& item) override {
    return lost_ ? gone() : world_->grasp(item);
  }
  RobotResult release(const std::string& item) override {
    return lost_ ? gone() : world_->release(item);
  }
  SkillResult skill(const std::string& name, const std::vector<Term>& args) override {
    if (!lost_) return world_->skill(name, args);
    SkillResult r;
    r.failure = FailureKind::kRobotLost;
    r.detail = "robot lost";
    return r;
  }
  RobotResult say(const std::string& text) override { return lost_ ? gone() : world_->say(text); }
  RobotResult face(Emotion emotion, double intensity) override {
    return lost_ ? gone() : world_->face(emotion, intensity);
  }
  ListenResult listen() override { return lost_ ? ListenResult{} : world_->listen(); }
  std::optional<RobotWhereabouts> whereabouts() override {
    return lost_ ? std::nullopt : world_->whereabouts();
  }

  std::string link() const override { return lost_ ? "lost" : "alive"; }
  std::optional<nlohmann::json> truth() override {
    nlohmann::json truth = nlohmann::json::object();
    for (const auto& l : domain_->locations) truth[l.id] = world_->contents(l.id);
    return truth;
  }
  std::optional<std::vector<Term>> truth_facts() override { return world_->facts(); }
  std::optional<nlohmann::json> truth_handed_over() override { return world_->handed_over(); }
  nlohmann::json info() const override { return {{"kind", "sim"}, {"link", "in_process"}}; }
  void reset_world(const std::string& path) override {
    auto spec = sim::load_world_file(path, *domain_);
    if (!spec) throw std::runtime_error(spec.error().str());
    world_ = std::make_unique<sim::SimWorld>(*domain_, std::move(spec).value());
  }

 private:
  std::unique_ptr<Domain> domain_;
  std::unique_ptr<sim::SimWorld> world_;
  std::atomic<bool> lost_{false};
  static RobotResult gone() { return {FailureKind::kRobotLost, "robot lost", ""}; }
};

}  // namespace situate::server::testing
