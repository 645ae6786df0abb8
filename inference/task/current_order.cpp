#include "inference/task/current_order.hpp"

namespace situate {

void CurrentOrder::update(const std::string& status, std::string reason) {
  sink_.on_order({current_.order_id, current_.content, status, std::move(reason)});
  if (status == "delivered" || status == "failed") current_ = {};
}

void CurrentOrder::not_understood(std::string reason) {
  if (!current_.order_id.empty())
    sink_.on_order({current_.order_id, current_.content, "failed", std::move(reason)});
  current_ = {};
}

}  // namespace situate
