#include "server/order_queue.hpp"

#include <algorithm>
#include <vector>

#include "inference/delivery_time.hpp"

namespace situate::server {

using nlohmann::json;

class OrderQueue::RobotInbox final : public Inbox {
 public:
  RobotInbox(OrderQueue& queue, std::string robot) : queue_(queue), robot_(std::move(robot)) {}
  std::optional<InputEvent> next() override { return queue_.next(robot_); }

 private:
  OrderQueue& queue_;
  const std::string robot_;
};

OrderQueue::OrderQueue(const Domain& domain, std::vector<std::string> robots)
    : domain_(domain), robots_(std::move(robots)) {
  for (const auto& r : robots_) {
    inboxes_[r] = std::make_unique<RobotInbox>(*this, r);
    reports_[r];
  }
}

OrderQueue::~OrderQueue() = default;

Inbox& OrderQueue::inbox(const std::string& robot) {
  return *inboxes_.at(robot);
}

std::string OrderQueue::out_of_stock(const std::string& item, int wanted) const {
  std::lock_guard lk(mutex_);
  const auto held = units_.find(item);
  const int units = held == units_.end() ? 0 : held->second;
  int promised = 0;
  for (const auto& [robot, o] : serving_) promised += o.item == item ? 1 : 0;
  for (const auto& q : waiting_) promised += q.item == item ? 1 : 0;
  const bool consumed = !domain_.robot.handover.empty();
  const int left = consumed ? units - promised : units;
  if (units > 0 && left >= (consumed ? wanted : 1)) return "";
  if (units == 0) return "the robot believes none is left";
  if (left <= 0)
    return "the " + std::to_string(units) + " left " + (units == 1 ? "is" : "are") +
           " promised to orders ahead of yours";
  return "only " + std::to_string(left) + " " + (left == 1 ? "is" : "are") + " left for you, not " +
         std::to_string(wanted);
}

void OrderQueue::push(Order o) {
  std::lock_guard lk(mutex_);
  waiting_.push_back(std::move(o));
}

void OrderQueue::hear(InputEvent e) {
  std::lock_guard lk(mutex_);
  if (e.order_id.number()) {
    heard_.push_back(std::move(e));
    return;
  }
  for (auto& [robot, reports] : reports_) reports.push_back(e);  // every robot hears a report
}

std::optional<InputEvent> OrderQueue::next(const std::string& robot) {
  std::lock_guard lk(mutex_);
  if (auto& reports = reports_.at(robot); !reports.empty()) {
    InputEvent e = std::move(reports.front());
    reports.pop_front();
    return e;
  }
  // A robot asks for an order when it has none: the robot that comes free first takes the
  // oldest order waiting; a robot that cannot serve takes none.
  if (unavailable_.count(robot)) return std::nullopt;
  while (!heard_.empty()) {
    InputEvent e = std::move(heard_.front());
    heard_.pop_front();
    const auto id = e.order_id.number();
    const auto it =
        std::find_if(waiting_.begin(), waiting_.end(), [&](const Order& q) { return q.id == *id; });
    if (it == waiting_.end()) continue;  // cancelled while it waited
    serving_[robot] = *it;
    waiting_.erase(it);
    return e;
  }
  return std::nullopt;
}

std::string OrderQueue::serving_robot(std::int64_t id) const {
  std::lock_guard lk(mutex_);
  for (const auto& [robot, o] : serving_)
    if (o.id == id) return robot;
  return "";
}

json OrderQueue::place(std::int64_t id) const {
  std::lock_guard lk(mutex_);
  const auto time_of = [&](const Order& o) {
    const auto at = places_.find(o.item);
    return delivery_time(domain_, o.item, at == places_.end() ? domain_.robot.home : at->second);
  };
  // Each robot comes free when the order it serves is done (timed whole: how far it has come
  // is not known here); the line ahead is shared among them, the one free first taking the next.
  std::map<std::string, double> free_at;
  for (const auto& r : robots_) free_at[r] = 0.0;
  bool estimated = true;
  std::size_t position = 0;
  for (const auto& [robot, o] : serving_) {
    ++position;
    if (o.id == id)
      return {{"position", position},
              {"ahead", position - 1},
              {"serving", true},
              {"robot", robot},
              {"estimated_wait_s", 0.0}};
    if (const auto t = time_of(o))
      free_at[robot] += *t;
    else
      estimated = false;
  }
  for (const auto& q : waiting_) {
    auto first = std::min_element(free_at.begin(), free_at.end(),
                                  [](const auto& a, const auto& b) { return a.second < b.second; });
    ++position;
    if (q.id == id)
      return {{"position", position},
              {"ahead", position - 1},
              {"serving", false},
              {"robot", nullptr},
              {"estimated_wait_s", estimated ? json(first->second) : json(nullptr)}};
    if (const auto t = time_of(q))
      first->second += *t;
    else
      estimated = false;
  }
  return nullptr;
}

json OrderQueue::serving_order(const std::string& robot) const {
  std::lock_guard lk(mutex_);
  const auto it = serving_.find(robot);
  if (it == serving_.end()) return nullptr;
  return {{"id", it->second.id}, {"item", it->second.item}};
}

OrderQueue::Cancel OrderQueue::cancel(std::int64_t id, std::string& item) {
  std::lock_guard lk(mutex_);
  for (const auto& [robot, o] : serving_)
    if (o.id == id) return Cancel::kServed;
  const auto it =
      std::find_if(waiting_.begin(), waiting_.end(), [&](const Order& q) { return q.id == id; });
  if (it == waiting_.end()) return Cancel::kNotWaiting;
  item = it->item;
  waiting_.erase(it);
  return Cancel::kCancelled;
}

void OrderQueue::believe(const std::string& robot, std::map<std::string, int> units,
                         std::map<std::string, std::string> places, std::optional<Order> serving) {
  std::lock_guard lk(mutex_);
  units_ = std::move(units);
  places_ = std::move(places);
  const auto w = withdrawn_.find(robot);
  if (serving && w != withdrawn_.end() && w->second == serving->id) return;  // not its own now
  if (w != withdrawn_.end()) withdrawn_.erase(w);  // it has let the withdrawn order go
  if (serving)
    serving_[robot] = std::move(*serving);
  else
    serving_.erase(robot);
}

std::optional<std::int64_t> OrderQueue::requeue(const std::string& robot) {
  std::lock_guard lk(mutex_);
  const auto it = serving_.find(robot);
  if (it == serving_.end()) return std::nullopt;
  // Only to a robot that can take it: a robot alone, or a fleet with none left, keeps its order
  // and asks for help about it, as the paper's robot does.
  const bool another = std::any_of(robots_.begin(), robots_.end(), [&](const std::string& r) {
    return r != robot && !unavailable_.count(r);
  });
  if (!another) return std::nullopt;
  const Order o = it->second;
  serving_.erase(it);
  withdrawn_[robot] = o.id;
  waiting_.push_front(o);
  heard_.push_front({Term("request", {Term(o.item)}), OrderId::stored(o.id)});
  return o.id;
}

bool OrderQueue::withdrawn(const std::string& robot, std::int64_t id) const {
  std::lock_guard lk(mutex_);
  const auto it = withdrawn_.find(robot);
  return it != withdrawn_.end() && it->second == id;
}

void OrderQueue::set_available(const std::string& robot, bool available) {
  std::lock_guard lk(mutex_);
  if (available)
    unavailable_.erase(robot);
  else
    unavailable_.insert(robot);
}

void OrderQueue::clear() {
  std::lock_guard lk(mutex_);
  waiting_.clear();
  heard_.clear();
  for (auto& [robot, reports] : reports_) reports.clear();
  serving_.clear();
  withdrawn_.clear();
}

}  // namespace situate::server
