#pragma once
// The orders waiting for the fleet, in the order they came, and what it believes is in stock:
// which orders may be accepted (out of stock: none left, or the units left are promised to the
// orders ahead), each order's place in the line with a wait timed from the domain's travel and
// action times, and an operator's cancel of an order that waits. It holds each robot's Inbox
// too: the orders and reports people placed reach the dialogue managers from here, each order
// to one robot in the order they came (the robot that comes free first takes the next), each
// report to every robot, and an order cancelled while it waited is never heard. Thread-safe:
// the I/O threads place, read and cancel; the workers hear what was asked, take inputs up and
// tell what their robots believe.
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "inference/domain.hpp"
#include "inference/task/inbox.hpp"

namespace situate::server {

class OrderQueue final {
 public:
  struct Order {
    std::int64_t id = 0;
    std::string item;
  };
  // `domain` must outlive the queue; `robots` are the fleet's names, in the configuration's
  // order (one robot: one name).
  OrderQueue(const Domain& domain, std::vector<std::string> robots);
  ~OrderQueue();
  OrderQueue(const OrderQueue&) = delete;
  OrderQueue& operator=(const OrderQueue&) = delete;

  // Why `wanted` more units of `item` cannot be promised ("" when they can): the fleet believes
  // none is in the world, or, where what is handed over leaves it (RobotSpec::handover), the
  // orders waiting and served have taken the units left. Elsewhere an item delivered stays in
  // the world to be fetched again, so one believed unit serves every order.
  std::string out_of_stock(const std::string& item, int wanted) const;
  // An order accepted: it waits in line from now on.
  void push(Order o);
  // What people asked reaches the inboxes: an order pushed before (its id the store's number),
  // heard by the one robot that takes it, or a report, heard by every robot. Worker thread, so
  // that the order's own event comes before the robot's.
  void hear(InputEvent e);
  // Robot `robot`'s inbox (inference/task/inbox.hpp): the reports it has not heard yet, then
  // the next order heard, in the order heard; an order taken is served by that robot from
  // now on, and one cancelled while it waited is left out. It lives as long as the queue.
  Inbox& inbox(const std::string& robot);
  // {position, ahead, serving, robot, estimated_wait_s} of an order waiting or served; null
  // otherwise. The wait: the orders ahead shared among the robots as each comes free (the one
  // free first takes the next), each timed from the domain's travel and action times.
  nlohmann::json place(std::int64_t id) const;
  // The robot that serves order `id`; "" when none does (it waits, or has ended).
  std::string serving_robot(std::int64_t id) const;
  // The order robot `robot` serves, as {id, item}; null when it serves none.
  nlohmann::json serving_order(const std::string& robot) const;
  enum class Cancel { kCancelled, kServed, kNotWaiting };
  // Takes a waiting order out of the line; the item it waited for comes back in `item`.
  Cancel cancel(std::int64_t id, std::string& item);
  // What robot `robot` believes now (units of each item in the world, held ones included, and
  // a place each is believed at) and the order it serves (none once it has ended). Its worker's
  // thread, after every step.
  void believe(const std::string& robot, std::map<std::string, int> units,
               std::map<std::string, std::string> places, std::optional<Order> serving);
  // Whether robot `robot` can serve (its link is alive): a robot that cannot takes no new
  // order (it still hears reports). Every robot can until told otherwise. Any thread.
  void set_available(const std::string& robot, bool available);
  // Failover: the order robot `robot` serves goes back to the head of the line, for the next
  // robot free to take; what `robot` still does about it no longer counts (withdrawn). Its id;
  // nullopt when it served none, or when no other robot can serve (a robot alone keeps its
  // order and asks for help, as before).
  std::optional<std::int64_t> requeue(const std::string& robot);
  // Whether order `id` was taken from robot `robot` (requeue) while its dialogue manager may
  // still be at it.
  bool withdrawn(const std::string& robot, std::int64_t id) const;
  // A reset: every order has been failed, and a new robot hears none of them (nor the reports).
  void clear();

 private:
  class RobotInbox;
  std::optional<InputEvent> next(const std::string& robot);

  const Domain& domain_;
  const std::vector<std::string> robots_;
  mutable std::mutex mutex_;
  std::deque<Order> waiting_;
  std::deque<InputEvent> heard_;                           // orders, in the order they came
  std::map<std::string, std::deque<InputEvent>> reports_;  // per robot, not heard yet
  std::map<std::string, Order> serving_;                   // robot -> the order it serves
  std::set<std::string> unavailable_;
  std::map<std::string, std::int64_t> withdrawn_;  // robot -> the order requeued from it // robots
                                                   // whose link is lost
  std::map<std::string, std::unique_ptr<RobotInbox>> inboxes_;
  // What the fleet believes, as the robot that stepped last left it.
  std::map<std::string, int> units_;
  std::map<std::string, std::string> places_;
};

}  // namespace situate::server
