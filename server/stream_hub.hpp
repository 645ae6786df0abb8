#pragma once
// Fans events out to every WebSocket subscriber (after Beast's chat-multi example): the
// subscriber list is copied as weak pointers under the lock and the messages are handed over
// after it is released, so a slow subscriber never holds the lock and a closing one is simply
// skipped. Each subscriber owns a bounded queue (see StreamSubscriber::deliver).
#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace situate::server {

class StreamSubscriber {
 public:
  virtual ~StreamSubscriber() = default;
  // Takes one message to send. Called on any thread; must return at once (post to the
  // session's strand, never write here). A subscriber whose queue is full drops the client.
  virtual void deliver(std::shared_ptr<const std::string> message) = 0;
  // Closes the client as the server shuts down (a going-away close). Any thread.
  virtual void shutdown() = 0;
};

class StreamHub {
 public:
  void join(const std::shared_ptr<StreamSubscriber>& s);
  void leave(const StreamSubscriber* s);
  // Sends one message to every subscriber; returns how many it was handed to.
  std::size_t publish(std::string message);
  void shutdown_all();
  std::size_t size() const;

 private:
  std::vector<std::weak_ptr<StreamSubscriber>> snapshot() const;

  mutable std::mutex mutex_;
  std::vector<std::pair<const StreamSubscriber*, std::weak_ptr<StreamSubscriber>>> subscribers_;
};

}  // namespace situate::server
