#include "server/order_queue.hpp"

#include <algorithm>
#include <vector>

#include "inference/delivery_time.hpp"

namespace situate::server {

using nlohmann::json;

std::string OrderQueue::out_of_stock(const std::string& item, int wanted) const {
  std::lock_guard lk(mutex_);
  const auto held = units_.find(item);
  const int units = held == units_.end() ? 0 : held->second;
  int promised = serving_ && serving_->item == item ? 1 : 0;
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
  heard_.push_back(std::move(e));
}

std::optional<InputEvent> OrderQueue::next() {
  std::lock_guard lk(mutex_);
  while (!heard_.empty()) {
    InputEvent e = std::move(heard_.front());
    heard_.pop_front();
    const auto id = e.order_id.number();
    if (!id) return e;  // a report
    const auto it =
        std::find_if(waiting_.begin(), waiting_.end(), [&](const Order& q) { return q.id == *id; });
    if (it == waiting_.end()) continue;  // cancelled while it waited
    serving_ = *it;
    waiting_.erase(it);
    return e;
  }
  return std::nullopt;
}

json OrderQueue::place(std::int64_t id) const {
  std::lock_guard lk(mutex_);
  std::vector<const Order*> line;
  if (serving_) line.push_back(&*serving_);
  for (const auto& q : waiting_) line.push_back(&q);
  double wait = 0.0;
  bool estimated = true;
  for (std::size_t k = 0; k < line.size(); ++k) {
    if (line[k]->id == id)
      return {{"position", k + 1},
              {"ahead", k},
              {"serving", serving_ && k == 0},
              {"estimated_wait_s", estimated ? json(wait) : json(nullptr)}};
    const auto at = places_.find(line[k]->item);
    const auto t = delivery_time(domain_, line[k]->item,
                                 at == places_.end() ? domain_.robot.home : at->second);
    if (t)
      wait += *t;
    else
      estimated = false;
  }
  return nullptr;
}

OrderQueue::Cancel OrderQueue::cancel(std::int64_t id, std::string& item) {
  std::lock_guard lk(mutex_);
  if (serving_ && serving_->id == id) return Cancel::kServed;
  const auto it =
      std::find_if(waiting_.begin(), waiting_.end(), [&](const Order& q) { return q.id == id; });
  if (it == waiting_.end()) return Cancel::kNotWaiting;
  item = it->item;
  waiting_.erase(it);
  return Cancel::kCancelled;
}

void OrderQueue::believe(std::map<std::string, int> units,
                         std::map<std::string, std::string> places, std::optional<Order> serving) {
  std::lock_guard lk(mutex_);
  units_ = std::move(units);
  places_ = std::move(places);
  serving_ = std::move(serving);
}

void OrderQueue::clear() {
  std::lock_guard lk(mutex_);
  waiting_.clear();
  heard_.clear();
  serving_.reset();
}

}  // namespace situate::server
