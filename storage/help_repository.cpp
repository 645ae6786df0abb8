// The help_requests table's SQL, on the request connection and the writer's.
#include "storage/help_repository.hpp"

#include <stdexcept>

#include "storage/row.hpp"

namespace situate {

namespace {

constexpr const char* kHelpColumns =
    "id, run_id, request_id, task, situation, question, reason, status, answer, created, answered";

std::string select_help(const char* rest) {
  return std::string("SELECT ") + kHelpColumns + " FROM help_requests " + rest;
}

HelpRecord read_help(const sqlite::Statement& s) {
  HelpRecord h;
  h.id = s.int64(0);
  h.run_id = s.int64(1);
  h.request_id = s.int64(2);
  h.task = s.text(3);
  h.situation = s.text(4);
  h.question = s.text(5);
  h.reason = s.text(6);
  h.status = s.text(7);
  if (!s.is_null(8)) h.answer = s.text(8);
  h.created_ms = s.int64(9);
  if (!s.is_null(10)) h.answered_ms = s.int64(10);
  return h;
}

}  // namespace

nlohmann::json to_json(const HelpRecord& h) {
  using nlohmann::json;
  json j = {{"id", h.id},         {"run_id", h.run_id},       {"request_id", h.request_id},
            {"task", h.task},     {"situation", h.situation}, {"question", h.question},
            {"reason", h.reason}, {"status", h.status},       {"created_ms", h.created_ms}};
  j["answer"] = h.answer ? json(*h.answer) : json(nullptr);
  j["answered_ms"] = h.answered_ms ? json(*h.answered_ms) : json(nullptr);
  return j;
}

Result<std::int64_t> HelpRepository::record(const HelpEvent& e) {
  const std::int64_t run = db_.current_run().load();
  return db_.with([&](sqlite::Database& db) -> std::int64_t {
    if (run == 0)
      throw std::runtime_error("no run started: call start_run() before recording help requests");
    const auto id = storage::upsert_help(db, run, e, now_ms());
    if (!id)
      throw std::runtime_error("help request " + std::to_string(e.request.id) + " was not written");
    return *id;
  });
}

Result<std::vector<HelpRecord>> HelpRepository::list(const HelpQuery& q) {
  return db_.with([&](sqlite::Database& db) {
    std::vector<HelpRecord> out;
    auto s = db.prepare(select_help("WHERE (?1 = '' OR status = ?1) ORDER BY id DESC"));
    s.bind(1, q.status);
    while (s.step()) out.push_back(read_help(s));
    return out;
  });
}

Result<std::optional<HelpRecord>> HelpRepository::get(std::int64_t id) {
  return db_.with([&](sqlite::Database& db) {
    auto s = db.prepare(select_help("WHERE id = ?1"));
    s.bind(1, id);
    return s.step() ? std::optional<HelpRecord>(read_help(s)) : std::optional<HelpRecord>();
  });
}

Result<HelpRecord> HelpRepository::answer(std::int64_t id, const std::string& answer) {
  return db_.with([&](sqlite::Database& db) {
    sqlite::Transaction tx(db);
    auto s = db.prepare(
        std::string("UPDATE help_requests SET status = 'answered', answer = ?2, answered = ?3 "
                    "WHERE id = ?1 AND status = 'pending' RETURNING ") +
        kHelpColumns);
    s.bind_all(id, answer, now_ms());
    if (!s.step()) {
      s.reset();
      auto e = db.prepare("SELECT status FROM help_requests WHERE id = ?1");
      e.bind(1, id);
      if (!e.step()) throw std::runtime_error("no help request " + std::to_string(id));
      throw std::runtime_error("help request " + std::to_string(id) + " is " + e.text(0) +
                               ", not pending");
    }
    HelpRecord h = read_help(s);
    s.reset();
    tx.commit();
    return h;
  });
}

Result<bool> HelpRepository::expire(std::int64_t id) {
  return db_.with([&](sqlite::Database& db) {
    auto s = db.prepare(
        "UPDATE help_requests SET status = 'expired', answer = 'give_up', answered = ?2 "
        "WHERE id = ?1 AND status = 'pending' RETURNING id");
    s.bind_all(id, now_ms());
    const bool expired = s.step();
    s.reset();
    return expired;
  });
}

namespace storage {

std::optional<std::int64_t> upsert_help(sqlite::Database& db, std::int64_t run_id,
                                        const HelpEvent& e, std::int64_t time_ms) {
  const auto request_id = static_cast<std::int64_t>(e.request.id);
  if (!e.answered) {
    db.prepare(
          "INSERT INTO help_requests(run_id, request_id, task, situation, question, reason, "
          "status, created) VALUES (?1, ?2, ?3, ?4, ?5, ?6, 'pending', ?7) "
          "ON CONFLICT(run_id, request_id) DO NOTHING")
        .bind_all(run_id, request_id, e.request.task, e.request.situation, e.request.question.str(),
                  e.request.reason, time_ms)
        .run();
  } else {
    // The dialogue manager took an answer (perhaps given through answer()).
    db.prepare(
          "INSERT INTO help_requests(run_id, request_id, task, situation, question, reason, "
          "status, answer, created, answered) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?9, ?7, ?8, ?8) "
          "ON CONFLICT(run_id, request_id) DO UPDATE SET status = excluded.status, "
          "answer = excluded.answer, answered = COALESCE(answered, excluded.answered)")
        .bind_all(run_id, request_id, e.request.task, e.request.situation, e.request.question.str(),
                  e.request.reason, e.answer.str(), time_ms,
                  std::string(e.expired ? "expired" : "answered"))
        .run();
  }
  auto s = db.prepare("SELECT id FROM help_requests WHERE run_id = ?1 AND request_id = ?2");
  s.bind_all(run_id, request_id);
  if (!s.step()) return std::nullopt;
  return s.int64(0);
}

nlohmann::json help_of_run(sqlite::Database& db, std::int64_t run_id) {
  nlohmann::json out = nlohmann::json::array();
  auto s = db.prepare(select_help("WHERE run_id = ?1 ORDER BY id"));
  s.bind(1, run_id);
  while (s.step()) out.push_back(to_json(read_help(s)));
  return out;
}

}  // namespace storage
}  // namespace situate
