#include "server/help_ledger.hpp"

#include "server/store_failure.hpp"

namespace situate::server {

void HelpLedger::on_help(const HelpEvent& e) {
  stored_.reset();
  if (auto id = store_.help().record(e))
    stored_ = *id;
  else
    store_failure(id.error());  // logged; the stream still tells the operator, without an id
  if (!e.answered) {
    since_ = std::chrono::steady_clock::now();
    waiting_id_ = stored_.value_or(0);
  } else {
    since_.reset();
  }
}

std::optional<std::chrono::steady_clock::time_point> HelpLedger::deadline(int timeout_s) const {
  if (!since_ || timeout_s <= 0) return std::nullopt;
  return *since_ + std::chrono::seconds(timeout_s);
}

}  // namespace situate::server
