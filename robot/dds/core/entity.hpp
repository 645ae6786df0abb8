#pragma once
// Thin RAII owners over the Cyclone DDS C API. Each DDS entity is one C++ object that deletes
// its handle (and, as DDS does, every entity created under it) when destroyed; QoS and
// listeners own their C objects the same way. Creating an entity that DDS refuses throws
// DdsError: a refused entity is a configuration fault, found at start, never mid-task.
//
// Only robot/dds includes this header: the DDS C headers stay out of the rest of the tree.
#include <dds/dds.h>

#include <chrono>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace situate::dds {

class DdsError : public std::runtime_error {
 public:
  // "what: DDS's words for code"; a refusal by DDS Security says so, since its words alone
  // ("Not Allowed By Security") do not say whose permissions refused.
  DdsError(const std::string& what, dds_return_t code)
      : std::runtime_error(what + ": " + dds_strretcode(code) +
                           (code == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY
                                ? " (this participant's DDS Security permissions do not grant it)"
                                : "")),
        code_(code) {}
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

// Throws DdsError when `rc` is a DDS error code; returns it otherwise.
inline dds_return_t check(dds_return_t rc, const std::string& what) {
  if (rc < 0) throw DdsError(what, rc);
  return rc;
}

// The name of a topic entity, for messages ("" when DDS cannot tell).
inline std::string topic_name(dds_entity_t topic) {
  char name[256] = {};
  return dds_get_name(topic, name, sizeof name) < 0 ? std::string() : std::string(name);
}

inline dds_duration_t to_dds(std::chrono::nanoseconds d) {
  return static_cast<dds_duration_t>(d.count());
}

// An owned entity handle. Move-only; 0 means none.
class Entity {
 public:
  Entity() = default;
  Entity(dds_entity_t handle, const std::string& what) : h_(check(handle, what)) {}
  ~Entity() { reset(); }
  Entity(Entity&& o) noexcept : h_(std::exchange(o.h_, 0)) {}
  Entity& operator=(Entity&& o) noexcept {
    if (this != &o) {
      reset();
      h_ = std::exchange(o.h_, 0);
    }
    return *this;
  }
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  dds_entity_t get() const { return h_; }
  void reset() {
    if (h_ > 0) dds_delete(h_);
    h_ = 0;
  }

 private:
  dds_entity_t h_ = 0;
};

// A QoS policy set, built fluently: Qos().reliable().keep_last(16).
class Qos {
 public:
  Qos() : q_(dds_create_qos()) {}
  ~Qos() { dds_delete_qos(q_); }
  Qos(const Qos& o) : q_(dds_create_qos()) { dds_copy_qos(q_, o.q_); }
  Qos& operator=(const Qos& o) {
    if (this != &o) dds_copy_qos(q_, o.q_);
    return *this;
  }

  Qos& reliable(std::chrono::milliseconds max_blocking = std::chrono::milliseconds(100)) {
    dds_qset_reliability(q_, DDS_RELIABILITY_RELIABLE, to_dds(max_blocking));
    return *this;
  }
  Qos& best_effort() {
    dds_qset_reliability(q_, DDS_RELIABILITY_BEST_EFFORT, 0);
    return *this;
  }
  Qos& keep_last(int depth) {
    dds_qset_history(q_, DDS_HISTORY_KEEP_LAST, depth);
    return *this;
  }
  Qos& volatile_durability() {
    dds_qset_durability(q_, DDS_DURABILITY_VOLATILE);
    return *this;
  }
  Qos& transient_local() {
    dds_qset_durability(q_, DDS_DURABILITY_TRANSIENT_LOCAL);
    return *this;
  }
  Qos& deadline(std::chrono::nanoseconds period) {
    dds_qset_deadline(q_, to_dds(period));
    return *this;
  }
  Qos& liveliness_automatic(std::chrono::nanoseconds lease) {
    dds_qset_liveliness(q_, DDS_LIVELINESS_AUTOMATIC, to_dds(lease));
    return *this;
  }
  // USER_DATA: bytes every matched endpoint can read (rmw_cyclonedds_cpp's client and
  // service ids).
  Qos& user_data(const std::string& bytes) {
    dds_qset_userdata(q_, bytes.data(), bytes.size());
    return *this;
  }
  Qos& partition(const std::string& name) {
    dds_qset_partition1(q_, name.c_str());
    return *this;
  }

  const dds_qos_t* get() const { return q_; }

 private:
  dds_qos_t* q_;
};

// A listener: callbacks that DDS runs on its own threads. The callback argument is fixed at
// creation; the owner of `arg` must outlive every entity the listener is set on.
class Listener {
 public:
  explicit Listener(void* arg) : l_(dds_create_listener(arg)) {}
  ~Listener() { dds_delete_listener(l_); }
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;
  dds_listener_t* get() const { return l_; }

 private:
  dds_listener_t* l_;
};

// A DDS domain created with a configuration of its own (a list of file:// URIs and XML
// fragments, as CYCLONEDDS_URI holds) instead of the environment's: for a process that holds
// participants of another configuration than its programs' (a test's intruder, a benchmark's
// secure link). Every participant then created on `id` in this process joins it (DdsRobot's
// included); deleting it deletes them. One per id and process at a time.
class DdsDomain : public Entity {
 public:
  DdsDomain(dds_domainid_t id, const std::string& config)
      : Entity(dds_create_domain(id, config.c_str()), "create domain") {}
};

class Participant : public Entity {
 public:
  explicit Participant(dds_domainid_t domain)
      : Entity(dds_create_participant(domain, nullptr, nullptr), "create participant") {}
};

class Publisher : public Entity {
 public:
  Publisher(const Participant& p, const Qos& qos)
      : Entity(dds_create_publisher(p.get(), qos.get(), nullptr), "create publisher") {}
};

class Subscriber : public Entity {
 public:
  Subscriber(const Participant& p, const Qos& qos)
      : Entity(dds_create_subscriber(p.get(), qos.get(), nullptr), "create subscriber") {}
};

// T is the idlc-generated C struct; TopicType<T>::descriptor() names its descriptor (wire.hpp).
template <class T>
struct TopicType;

template <class T>
class Topic : public Entity {
 public:
  Topic(const Participant& p, const std::string& name, const Qos& qos)
      : Entity(dds_create_topic(p.get(), &TopicType<T>::descriptor(), name.c_str(), qos.get(),
                                nullptr),
               "create topic " + name) {}
};

template <class T>
class Writer : public Entity {
 public:
  Writer(const Publisher& pub, const Topic<T>& topic, const Qos& qos)
      : Entity(dds_create_writer(pub.get(), topic.get(), qos.get(), nullptr),
               "create writer on " + topic_name(topic.get())) {}

  // Serialises `sample` (DDS keeps no pointer into it). Returns a DDS code (< 0: not written).
  dds_return_t write(const T& sample) const { return dds_write(get(), &sample); }

  // How many readers match this writer now.
  std::uint32_t matched() const {
    dds_publication_matched_status_t st{};
    if (dds_get_publication_matched_status(get(), &st) < 0) return 0;
    return st.current_count;
  }
};

template <class T>
class Reader : public Entity {
 public:
  Reader(const Subscriber& sub, const Topic<T>& topic, const Qos& qos,
         const Listener* listener = nullptr)
      : Entity(dds_create_reader(sub.get(), topic.get(), qos.get(),
                                 listener ? listener->get() : nullptr),
               "create reader on " + topic_name(topic.get())) {}

  // Takes every waiting sample, calling f(const T&) on each one with data (not on disposals),
  // or f(const T&, const dds_sample_info_t&) when f takes the sample's info too (its source
  // time stamp: when the writer wrote it, on the writer's clock), in arrival order, on loaned
  // memory. Returns how many samples were taken.
  template <class F>
  std::size_t take_each(F&& f) const {
    return take_each_from(get(), f);
  }
  // The same on a raw reader handle, as a listener callback receives it.
  template <class F>
  static std::size_t take_each_from(dds_entity_t reader, F&& f) {
    constexpr int kBatch = 16;
    std::size_t total = 0;
    for (;;) {
      void* samples[kBatch] = {};
      dds_sample_info_t infos[kBatch];
      const dds_return_t n = dds_take(reader, samples, infos, kBatch, kBatch);
      if (n <= 0) return total;
      struct Loan {
        dds_entity_t r;
        void** s;
        int32_t n;
        ~Loan() { dds_return_loan(r, s, n); }
      } loan{reader, samples, n};
      for (int i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        if constexpr (std::is_invocable_v<F&, const T&, const dds_sample_info_t&>)
          f(*static_cast<const T*>(samples[i]), infos[i]);
        else
          f(*static_cast<const T*>(samples[i]));
      }
      total += static_cast<std::size_t>(n);
      if (n < kBatch) return total;
    }
  }

  // How many writers match this reader now.
  std::uint32_t matched() const {
    dds_subscription_matched_status_t st{};
    if (dds_get_subscription_matched_status(get(), &st) < 0) return 0;
    return st.current_count;
  }
};

// A waitset with one read condition: wakes when `reader` holds a sample (or on timeout).
class DataWait {
 public:
  template <class T>
  DataWait(const Participant& p, const Reader<T>& reader)
      : ws_(dds_create_waitset(p.get()), "create waitset"),
        cond_(dds_create_readcondition(reader.get(), DDS_ANY_STATE), "create read condition") {
    check(dds_waitset_attach(ws_.get(), cond_.get(), 0), "attach read condition");
  }
  // The same on several readers: wakes when any of them holds a sample. No readers: waits for
  // the timeout.
  DataWait(const Participant& p, const std::vector<dds_entity_t>& readers)
      : ws_(dds_create_waitset(p.get()), "create waitset") {
    for (const dds_entity_t r : readers) {
      conds_.emplace_back(dds_create_readcondition(r, DDS_ANY_STATE), "create read condition");
      check(dds_waitset_attach(ws_.get(), conds_.back().get(), 0), "attach read condition");
    }
  }
  // True when data is waiting; false on timeout.
  bool wait(std::chrono::nanoseconds timeout) const {
    dds_attach_t triggered = 0;
    return dds_waitset_wait(ws_.get(), &triggered, 1, to_dds(timeout)) > 0;
  }

 private:
  Entity ws_;
  Entity cond_;
  std::vector<Entity> conds_;
};

}  // namespace situate::dds
