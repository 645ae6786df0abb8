#include "server/stream_hub.hpp"

#include <algorithm>

namespace situate::server {

void StreamHub::join(const std::shared_ptr<StreamSubscriber>& s) {
  std::lock_guard lk(mutex_);
  subscribers_.emplace_back(s.get(), s);
}

void StreamHub::leave(const StreamSubscriber* s) {
  std::lock_guard lk(mutex_);
  std::erase_if(subscribers_, [&](const auto& e) { return e.first == s; });
}

std::vector<std::weak_ptr<StreamSubscriber>> StreamHub::snapshot() const {
  std::lock_guard lk(mutex_);
  std::vector<std::weak_ptr<StreamSubscriber>> out;
  out.reserve(subscribers_.size());
  for (const auto& e : subscribers_) out.push_back(e.second);
  return out;
}

std::size_t StreamHub::publish(std::string message) {
  const auto shared = std::make_shared<const std::string>(std::move(message));
  std::size_t n = 0;
  for (const auto& w : snapshot())
    if (auto s = w.lock()) {
      s->deliver(shared);
      ++n;
    }
  return n;
}

void StreamHub::shutdown_all() {
  for (const auto& w : snapshot())
    if (auto s = w.lock()) s->shutdown();
}

std::size_t StreamHub::size() const {
  std::lock_guard lk(mutex_);
  return subscribers_.size();
}

}  // namespace situate::server
