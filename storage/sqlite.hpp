#pragma once
// A thin RAII layer over the sqlite3 C API: a connection, prepared statements, transactions.
// Every failure throws sqlite::Error carrying the SQLite result code, SQLite's own message and
// the SQL that failed; nothing here aborts, so a full disk (SQLITE_FULL) or a locked database
// (SQLITE_BUSY after the busy timeout) is reported to the caller. A Database and its
// Statements belong to one thread at a time; the caller serializes.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace situate::sqlite {

class Error : public std::runtime_error {
 public:
  Error(int code, std::string sqlite_message, std::string sql);
  int code() const { return code_; }  // the extended result code
  const std::string& sqlite_message() const { return sqlite_message_; }
  const std::string& sql() const { return sql_; }
  bool is_full() const;  // SQLITE_FULL: disk full or max_page_count reached
  bool is_busy() const;  // SQLITE_BUSY / SQLITE_LOCKED: another connection holds the lock

 private:
  int code_;
  std::string sqlite_message_;
  std::string sql_;
};

class Statement {
 public:
  Statement() = default;
  Statement(sqlite3* db, std::string_view sql);  // prepares; throws on a syntax error
  Statement(Statement&& o) noexcept;
  Statement& operator=(Statement&& o) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  // Parameters are 1-based, as in SQLite.
  Statement& bind(int index, std::int64_t v);
  Statement& bind(int index, int v) { return bind(index, std::int64_t{v}); }
  Statement& bind(int index, double v);
  Statement& bind(int index, std::string_view v);  // copied (SQLITE_TRANSIENT)
  Statement& bind(int index, const char* v) { return bind(index, std::string_view(v)); }
  Statement& bind(int index, const std::string& v) { return bind(index, std::string_view(v)); }
  Statement& bind(int index, std::nullopt_t);
  template <class... Args>
  Statement& bind_all(const Args&... args) {
    int i = 0;
    (bind(++i, args), ...);
    return *this;
  }

  // true: a row is ready; false: the statement is done. Throws on any other result.
  bool step();
  // Steps to the end (for statements that return no rows).
  void run();
  void reset();  // ready to step again, bindings kept

  bool is_null(int col) const;
  std::int64_t int64(int col) const;
  double real(int col) const;
  std::string text(int col) const;  // "" for NULL

 private:
  [[noreturn]] void fail(int rc) const;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
};

class Database {
 public:
  // Opens (creating when missing) the database at `path` with a busy timeout. Throws.
  static Database open(const std::string& path, int busy_timeout_ms);
  Database(Database&& o) noexcept;
  Database& operator=(Database&& o) noexcept;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  ~Database();

  // Runs one or more statements without results (DDL, PRAGMA assignments).
  void exec(std::string_view sql);
  Statement prepare(std::string_view sql) { return Statement(db_, sql); }
  // The first column of the first row of `sql` (e.g. "PRAGMA user_version").
  std::int64_t query_int(std::string_view sql);
  std::string query_text(std::string_view sql);

  std::int64_t last_insert_rowid() const;
  std::int64_t changes() const;
  bool in_transaction() const;
  const std::string& path() const { return path_; }
  sqlite3* handle() { return db_; }

 private:
  Database(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  sqlite3* db_ = nullptr;
  std::string path_;
};

// BEGIN on construction; COMMIT by commit(); ROLLBACK when destroyed uncommitted (also when
// SQLite already rolled back on its own, e.g. after SQLITE_FULL). Immediate takes the write
// lock at once, so a busy database fails at BEGIN rather than half-way through.
class Transaction {
 public:
  enum class Mode { kDeferred, kImmediate };
  explicit Transaction(Database& db, Mode mode = Mode::kImmediate);
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction();
  void commit();

 private:
  Database& db_;
  bool open_ = true;
};

}  // namespace situate::sqlite
