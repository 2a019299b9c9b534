// A thin RAII layer over SQLite's C API for the run database.
//
// The run database must survive a kill -9 at any instant, so every state
// change goes through `Database::transaction` (BEGIN IMMEDIATE ... COMMIT,
// rolled back when the body throws) on a WAL-mode connection with
// synchronous=FULL. Statements bind by position and read columns by index;
// errors throw `DbError` carrying SQLite's message and the statement text,
// so nothing is lost on the way to the user.
//
// One connection may serve several threads (the LLM proposals of a
// generation run at once): `lock()` holds the connection's recursive mutex,
// and a transaction holds it from BEGIN to COMMIT, so another thread's
// statements never land inside it.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace rv::evo {

class DbError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A value bound to a statement parameter: NULL, integer, real or text.
using DbValue = std::variant<std::monostate, int64_t, double, std::string>;

class Statement {
 public:
  Statement(sqlite3* db, std::string_view sql);
  Statement(Statement&&) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  Statement& bind(int index, const DbValue& value);  // 1-based
  // Binds every value in order, starting at parameter 1.
  Statement& bind_all(const std::vector<DbValue>& values);
  // Advances to the next row; false when done. Throws on errors.
  bool step();
  // Runs to completion (for statements without rows).
  void run();

  bool is_null(int col) const;
  int64_t integer(int col) const;
  double real(int col) const;
  std::string text(int col) const;
  std::optional<double> optional_real(int col) const;
  std::optional<int64_t> optional_integer(int col) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  std::string sql_;
};

class Database {
 public:
  // Opens (creating when `create`) the file in WAL mode with a busy timeout,
  // so a feedback server or `revolvec runs` may read while the loop writes.
  static Database open(const std::string& path, bool create);
  Database(Database&&) noexcept;
  Database& operator=(Database&&) noexcept;
  Database(const Database&) = delete;
  ~Database();

  Statement prepare(std::string_view sql) const;
  void exec(std::string_view sql) const;  // one or more statements, no results
  // Runs `body` inside BEGIN IMMEDIATE / COMMIT; rolls back and rethrows on
  // an exception. Nested calls join the outer transaction.
  void transaction(const std::function<void()>& body);
  int64_t last_insert_id() const;
  const std::string& path() const { return path_; }
  // Held around a sequence of statements that must not interleave with
  // another thread's.
  std::unique_lock<std::recursive_mutex> lock() const { return std::unique_lock(*mutex_); }

 private:
  Database(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  sqlite3* db_ = nullptr;
  std::string path_;
  int depth_ = 0;
  std::unique_ptr<std::recursive_mutex> mutex_ = std::make_unique<std::recursive_mutex>();
};

}  // namespace rv::evo
