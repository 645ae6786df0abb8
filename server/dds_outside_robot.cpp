#include "server/dds_outside_robot.hpp"

#include <spdlog/spdlog.h>
#include <sys/stat.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <utility>

#include "inference/term.hpp"

namespace situate::server {
namespace {

// A JSON object the simulator published as text; nullopt when there is none or it is not one.
std::optional<nlohmann::json> json_object(const std::optional<std::string>& text) {
  if (!text) return std::nullopt;
  auto j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return std::nullopt;
  return j;
}

}  // namespace

std::string DdsOutsideRobot::link() const {
  return dds::to_string(robot_.link());
}

std::optional<std::int64_t> DdsOutsideRobot::silence_ms() const {
  const auto s = robot_.silence();
  return s ? std::optional<std::int64_t>(s->count()) : std::nullopt;
}

std::string DdsOutsideRobot::truth_file() const {
  if (truth_dir_.empty()) return "";
  return truth_dir_ + "/truth-" + std::to_string(resets_) + ".json";
}

// Read from the file, not from this robot's DDS: the other robots change it too, and each
// simulator publishes the truth only after its own commands. A snapshot asks three times (the
// contents, the facts, what was handed over): the file is read again only when it was replaced
// since (TruthFile writes by rename: a new inode, or a new time).
const std::optional<nlohmann::json>& DdsOutsideRobot::shared_truth() {
  const std::string path = truth_file();
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    cached_.reset();
    cached_key_.clear();
    return cached_;
  }
  std::string key = path + ":" + std::to_string(st.st_ino) + ":" +
                    std::to_string(st.st_mtim.tv_sec) + "." + std::to_string(st.st_mtim.tv_nsec) +
                    ":" + std::to_string(st.st_size);
  if (key == cached_key_) return cached_;
  cached_key_ = std::move(key);
  cached_.reset();
  std::ifstream in(path);
  if (!in) return cached_;
  auto j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_discarded() && j.is_object()) cached_ = std::move(j);
  return cached_;
}

std::optional<nlohmann::json> DdsOutsideRobot::truth() {
  if (!truth_dir_.empty()) {
    const auto& t = shared_truth();
    if (!t || !t->contains("contents")) return std::nullopt;
    return t->at("contents");
  }
  return json_object(robot_.sim_truth());
}

std::optional<nlohmann::json> DdsOutsideRobot::truth_handed_over() {
  if (!truth_dir_.empty()) {
    const auto& t = shared_truth();
    if (!t) return std::nullopt;
    return t->value("handed_over", nlohmann::json::object());
  }
  return json_object(robot_.sim_truth_handed_over());
}

std::optional<std::vector<Term>> DdsOutsideRobot::truth_facts() {
  nlohmann::json j;
  if (!truth_dir_.empty()) {
    const auto& t = shared_truth();
    if (!t) return std::nullopt;
    j = t->value("facts", nlohmann::json::array());
  } else {
    auto text = robot_.sim_truth_facts();
    if (!text) return std::nullopt;
    j = nlohmann::json::parse(*text, nullptr, false);
  }
  if (j.is_discarded() || !j.is_array()) return std::nullopt;
  std::vector<Term> facts;
  for (const auto& f : j)
    if (f.is_string())
      if (auto t = parse_term(f.get<std::string>()); t && t->is_ground())
        facts.push_back(std::move(t).value());
  return facts;
}

nlohmann::json DdsOutsideRobot::info() const {
  nlohmann::json j = {{"kind", kind_},
                      {"link", link()},
                      {"partition", robot_.options().partition},
                      {"dds_domain", robot_.options().domain}};
  if (const auto s = robot_.silence()) j["silence_ms"] = s->count();
  if (sim_) {
    j["sim_pid"] = sim_->pid();
    j["sim_restarts"] = sim_->restarts();
  }
  return j;
}

void DdsOutsideRobot::reset_world(const std::string& path) {
  if (!sim_) return;  // a real robot cannot be reset
  // A fleet's robots all start again in a new truth, made from the new world by the first of
  // them to start; the old one is left to the robots not yet restarted.
  if (!truth_dir_.empty()) ++resets_;
  sim_->restart_with_world(path, truth_file());
  robot_.wait_for_robot(std::chrono::seconds(10));
}

void DdsOutsideRobot::emergency_stop(bool engage) {
  if (!robot_.emergency_stop(
          engage, "situate-server",
          engage ? "the operator stopped the robot" : "the operator released the stop"))
    spdlog::error("the emergency stop could not be written to DDS");
}

std::string DdsOutsideRobot::reactive() const {
  return robot_.reactive();
}

}  // namespace situate::server
