// The robot's end of a ROS 2 action (ros2_action_server.hpp): how a reply waits for the client
// that asked, as rmw_cyclonedds_cpp's.
#include "robot/dds/ros2/ros2_action_server.hpp"

#include <array>
#include <chrono>
#include <sstream>
#include <thread>

namespace situate::dds::ros2 {

namespace {

// The value of `key` in a USER_DATA of "key=value;" pairs ("" when none).
std::string user_data_value(const dds_qos_t* qos, const std::string& key) {
  void* raw = nullptr;
  std::size_t size = 0;
  if (!qos || !dds_qget_userdata(qos, &raw, &size) || !raw) return "";
  const std::string data(static_cast<const char*>(raw), size);
  dds_free(raw);
  std::istringstream parts(data);
  for (std::string part; std::getline(parts, part, ';');)
    if (part.rfind(key + "=", 0) == 0) return part.substr(key.size() + 1);
  return "";
}

struct EndpointData {
  dds_builtintopic_endpoint_t* e;
  ~EndpointData() {
    if (!e) return;
    dds_delete_qos(e->qos);
    dds_free(e->topic_name);
    dds_free(e->type_name);
    dds_free(e);
  }
};

}  // namespace

void await_client(dds_entity_t request_reader, dds_entity_t reply_writer,
                  dds_instance_handle_t request_writer) {
  const EndpointData w{dds_get_matched_publication_data(request_reader, request_writer)};
  if (!w.e) return;  // gone: the reply goes nowhere
  const std::string id = user_data_value(w.e->qos, "clientid");
  if (id.empty()) return;
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
  do {
    std::array<dds_instance_handle_t, 64> readers{};
    const dds_return_t n =
        dds_get_matched_subscriptions(reply_writer, readers.data(), readers.size());
    for (dds_return_t i = 0; i < std::min<dds_return_t>(n, readers.size()); ++i) {
      const EndpointData r{dds_get_matched_subscription_data(reply_writer, readers[i])};
      if (r.e && user_data_value(r.e->qos, "clientid") == id) return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  } while (std::chrono::steady_clock::now() < until);
}

}  // namespace situate::dds::ros2
