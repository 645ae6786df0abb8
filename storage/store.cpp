// Opening the store, and the EventSink and maintenance calls it answers itself.
#include "storage/store.hpp"

#include <spdlog/spdlog.h>

#include <utility>

#include "storage/schema.hpp"

namespace situate {

void warn_in_log(const std::string& line) {
  spdlog::warn("{}", line);
}

Store::Store(StoreSettings settings, sqlite::Database request, sqlite::Database writer)
    : db_(settings, std::move(request)),
      writer_(std::move(settings), std::move(writer), db_.current_run()) {}

Store::~Store() {
  stop();
}

Result<std::unique_ptr<Store>> Store::open(StoreSettings settings) {
  const std::string path = settings.path;
  try {
    auto request = storage::open_connection(settings, /*durable=*/true);
    storage::migrate(request);
    auto writer = storage::open_connection(settings, /*durable=*/false);
    return std::unique_ptr<Store>(
        new Store(std::move(settings), std::move(request), std::move(writer)));
  } catch (const std::exception& e) {
    return Error{path, "", e.what()};
  }
}

void Store::on_situation(const SituationEvent& e) {
  writer_.enqueue(e);
}
void Store::on_emotion(const EmotionChange& e) {
  writer_.enqueue(e);
}
void Store::on_cycle(const CycleEvent& e) {
  writer_.enqueue(e);
}
void Store::on_help(const HelpEvent& e) {
  writer_.enqueue(e);
}
void Store::on_order(const OrderEvent& e) {
  writer_.enqueue(e);
}
void Store::on_robot(const RobotEvent& e) {
  writer_.enqueue(e);
}

bool Store::flush() {
  return writer_.flush();
}
void Store::stop() {
  writer_.stop();
}
void Store::pause_writer() {
  writer_.pause();
}
void Store::resume_writer() {
  writer_.resume();
}
WriterStats Store::writer_stats() const {
  return writer_.stats();
}

Result<RetentionReport> Store::apply_retention() {
  return db_.with([&](sqlite::Database& db) {
    sqlite::Transaction tx(db);
    RetentionReport r = storage::retain(db, db_.settings(), db_.current_run().load());
    tx.commit();
    return r;
  });
}

Result<std::string> Store::integrity_check() {
  return db_.with([&](sqlite::Database& db) {
    std::string out;
    auto s = db.prepare("PRAGMA integrity_check");
    while (s.step()) out += (out.empty() ? "" : "; ") + s.text(0);
    return out;
  });
}

int Store::schema_version() {
  auto v = db_.with(
      [&](sqlite::Database& db) { return static_cast<int>(db.query_int("PRAGMA user_version")); });
  return v ? *v : -1;
}

}  // namespace situate
