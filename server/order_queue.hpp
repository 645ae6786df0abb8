#pragma once
// The orders waiting for the robot, in the order they came, and what it believes is in stock:
// which orders may be accepted (out of stock: none left, or the units left are promised to the
// orders ahead), each order's place in the line with a wait timed from the domain's travel and
// action times, and an operator's cancel of an order that waits. It is the robot's Inbox too:
// the orders and reports people placed reach the dialogue manager from here, in the order they
// came, and an order cancelled while it waited is never heard. Thread-safe: the I/O threads
// place, read and cancel; the worker hears what was asked, takes inputs up and tells what the
// robot believes.
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "inference/domain.hpp"
#include "inference/task/inbox.hpp"

namespace situate::server {

class OrderQueue final : public Inbox {
 public:
  struct Order {
    std::int64_t id = 0;
    std::string item;
  };
  // `domain` must outlive the queue.
  explicit OrderQueue(const Domain& domain) : domain_(domain) {}

  // Why `wanted` more units of `item` cannot be promised ("" when they can): the robot believes
  // none is in the world, or, where what is handed over leaves it (RobotSpec::handover), the
  // orders waiting and served have taken the units left. Elsewhere an item delivered stays in
  // the world to be fetched again, so one believed unit serves every order.
  std::string out_of_stock(const std::string& item, int wanted) const;
  // An order accepted: it waits in line from now on.
  void push(Order o);
  // What people asked reaches the inbox: an order pushed before (its id the store's number),
  // or a report. Worker thread, so that the order's own event comes before the robot's.
  void hear(InputEvent e);
  // The next input asked, in the order heard; an order taken is served from now on, and one
  // cancelled while it waited is left out.
  std::optional<InputEvent> next() override;
  // {position, ahead, serving, estimated_wait_s} of an order waiting or served; null otherwise.
  nlohmann::json place(std::int64_t id) const;
  enum class Cancel { kCancelled, kServed, kNotWaiting };
  // Takes a waiting order out of the line; the item it waited for comes back in `item`.
  Cancel cancel(std::int64_t id, std::string& item);
  // What the robot believes now (units of each item in the world, held ones included, and a
  // place each is believed at) and the order it serves (none once it has ended). Worker thread,
  // after every step.
  void believe(std::map<std::string, int> units, std::map<std::string, std::string> places,
               std::optional<Order> serving);
  // A reset: every order has been failed, and a new robot hears none of them (nor the reports).
  void clear();

 private:
  const Domain& domain_;
  mutable std::mutex mutex_;
  std::deque<Order> waiting_;
  std::deque<InputEvent> heard_;  // the inbox, orders and reports in the order they came
  std::optional<Order> serving_;
  std::map<std::string, int> units_;
  std::map<std::string, std::string> places_;
};

}  // namespace situate::server
