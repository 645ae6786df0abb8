#pragma once
// The simulated world's truth, apart from any one robot: what is truly at every location, the
// true facts, what has left the world at a hand-over place, and each robot's body (where it is,
// what its arms hold). Several simulated robots act in one truth: what one takes no other
// sees, and what one holds stays in its arm when its controller stops.
//
// A TruthHost keeps a truth and lets one change run on it at a time. LocalTruth keeps it in the
// process (robots in one process, the tests); TruthFile keeps it in a file beside its lock, so
// that robots in processes of their own (situate-sim --name NAME --shared-truth FILE) act in one
// world, as real robots act in one store. Each change is read, made and written back under an
// exclusive lock, and written by rename: a process killed at any moment leaves the truth as it
// was before or after its change, never half of it.
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "inference/result.hpp"
#include "inference/term.hpp"

namespace situate::sim {

struct Body {
  std::string at;
  std::map<std::string, std::string> holding;  // arm -> item
  bool operator==(const Body&) const = default;
};

struct Truth {
  // location -> the products there, once per unit, in order
  std::map<std::string, std::vector<std::string>> contents;
  // the domain's static facts and the world's, as the robots' skills have changed them
  std::vector<Term> facts;
  std::map<std::string, int> handed_over;  // item -> how many units left the world so
  std::map<std::string, Body> bodies;      // robot name -> its body
  bool operator==(const Truth&) const = default;
};

nlohmann::json to_json(const Truth& t);
// `source` names what was read, for the error (the file, with a JSON pointer).
Result<Truth> truth_from_json(const nlohmann::json& j, const std::string& source);

class TruthHost {
 public:
  virtual ~TruthHost() = default;
  // Runs `change` on the truth, alone: no other change, in this process or another, runs
  // meanwhile. What it leaves is the truth from then on (a TruthFile writes nothing of a
  // change that throws).
  virtual void transact(const std::function<void(Truth&)>& change) = 0;
};

class LocalTruth final : public TruthHost {
 public:
  explicit LocalTruth(Truth initial) : truth_(std::move(initial)) {}
  void transact(const std::function<void(Truth&)>& change) override;

 private:
  std::mutex mutex_;
  Truth truth_;
};

class TruthFile final : public TruthHost {
 public:
  // The truth in `path` (its lock: `path`.lock). When the file does not exist yet it is made
  // with `initial`; when it does, `initial` is not used (another robot started the world).
  // Errors: the file cannot be made, read or parsed (with the file and JSON pointer).
  static Result<std::unique_ptr<TruthFile>> open(const std::string& path, const Truth& initial);
  ~TruthFile() override;
  TruthFile(const TruthFile&) = delete;
  TruthFile& operator=(const TruthFile&) = delete;

  // Throws std::runtime_error when the file cannot be read or written (a full disk, a file
  // removed under it): a simulator that cannot keep its world must not go on.
  void transact(const std::function<void(Truth&)>& change) override;
  const std::string& path() const { return path_; }

 private:
  TruthFile(std::string path, int lock_fd) : path_(std::move(path)), lock_fd_(lock_fd) {}
  Result<Truth> read() const;
  Result<bool> write(const Truth& t) const;

  std::string path_;
  int lock_fd_;
  std::mutex mutex_;  // the file lock is per open file, not per thread
};

}  // namespace situate::sim
