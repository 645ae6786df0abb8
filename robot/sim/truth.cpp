#include "robot/sim/truth.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "schemas/json_io.hpp"

namespace situate::sim {

using nlohmann::json;

json to_json(const Truth& t) {
  json facts = json::array();
  for (const auto& f : t.facts) facts.push_back(f.str());
  json bodies = json::object();
  for (const auto& [name, b] : t.bodies) bodies[name] = {{"at", b.at}, {"holding", b.holding}};
  return {{"contents", t.contents},
          {"facts", std::move(facts)},
          {"handed_over", t.handed_over},
          {"robots", std::move(bodies)}};
}

Result<Truth> truth_from_json(const json& j, const std::string& source) {
  auto fault = [&](std::string pointer, std::string message) {
    return Error{source, std::move(pointer), std::move(message)};
  };
  if (!j.is_object()) return fault("", "a truth is a JSON object");
  Truth t;
  try {
    if (const auto c = j.find("contents"); c != j.end())
      for (const auto& [loc, items] : c->items()) {
        auto& list = t.contents[loc];
        for (std::size_t i = 0; i < items.size(); ++i) {
          if (!items.at(i).is_string())
            return fault(pointer_join(pointer_join("/contents", loc), i), "an item id");
          list.push_back(items.at(i).get<std::string>());
        }
      }
    if (const auto f = j.find("facts"); f != j.end())
      for (std::size_t i = 0; i < f->size(); ++i) {
        const json& fact = f->at(i);
        auto term = fact.is_string() ? parse_term(fact.get<std::string>())
                                     : Result<Term>(Error{"", "", "a fact"});
        if (!term) return fault(pointer_join("/facts", i), term.error().message);
        t.facts.push_back(std::move(term).value());
      }
    if (const auto h = j.find("handed_over"); h != j.end())
      t.handed_over = h->get<std::map<std::string, int>>();
    if (const auto r = j.find("robots"); r != j.end())
      for (const auto& [name, b] : r->items()) {
        Body body;
        body.at = b.at("at").get<std::string>();
        body.holding = b.at("holding").get<std::map<std::string, std::string>>();
        t.bodies[name] = std::move(body);
      }
  } catch (const json::exception& e) {
    return fault("", std::string("not a truth: ") + e.what());
  }
  return t;
}

void LocalTruth::transact(const std::function<void(Truth&)>& change) {
  std::lock_guard lock(mutex_);
  change(truth_);
}

namespace {

// Holds the file lock for one change; released by the destructor, and by the kernel when
// the process dies holding it.
class FileLock {
 public:
  explicit FileLock(int fd) : fd_(fd) {
    while (::flock(fd_, LOCK_EX) != 0)
      if (errno != EINTR) throw std::runtime_error(std::string("flock: ") + std::strerror(errno));
  }
  ~FileLock() { ::flock(fd_, LOCK_UN); }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_;
};

bool exists(const std::string& path) {
  return ::access(path.c_str(), F_OK) == 0;
}

}  // namespace

Result<std::unique_ptr<TruthFile>> TruthFile::open(const std::string& path, const Truth& initial) {
  const std::string lock_path = path + ".lock";
  const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return Error{lock_path, "", std::string("cannot open: ") + std::strerror(errno)};
  std::unique_ptr<TruthFile> file(new TruthFile(path, fd));
  try {
    FileLock lock(fd);
    if (!exists(path)) {
      if (auto w = file->write(initial); !w) return w.error();
    } else if (auto r = file->read(); !r) {
      return r.error();
    }
  } catch (const std::runtime_error& e) {
    return Error{lock_path, "", e.what()};
  }
  return file;
}

TruthFile::~TruthFile() {
  ::close(lock_fd_);
}

Result<Truth> TruthFile::read() const {
  auto j = read_json_file(path_);
  if (!j) return j.error();
  return truth_from_json(*j, path_);
}

Result<bool> TruthFile::write(const Truth& t) const {
  // Written beside it, then renamed over it: readers see the old truth or the new, whole.
  const std::string tmp = path_ + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << to_json(t).dump() << '\n';
    out.flush();
    if (!out) return Error{tmp, "", "cannot write the truth"};
  }
  if (std::rename(tmp.c_str(), path_.c_str()) != 0)
    return Error{path_, "", std::string("cannot replace: ") + std::strerror(errno)};
  return true;
}

void TruthFile::transact(const std::function<void(Truth&)>& change) {
  std::lock_guard guard(mutex_);
  FileLock lock(lock_fd_);
  auto t = read();
  if (!t) throw std::runtime_error(t.error().str());
  change(*t);
  if (auto w = write(*t); !w) throw std::runtime_error(w.error().str());
}

}  // namespace situate::sim
