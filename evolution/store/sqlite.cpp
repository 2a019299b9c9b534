#include "evolution/store/sqlite.h"

#include <fmt/format.h>

#include <utility>

namespace rv::evo {

namespace {

// What to tell a user whose disk filled up: SQLite reports it as SQLITE_FULL,
// or as a plain I/O error when a write fails (EFBIG, EIO).
std::string hint(sqlite3* db) {
  int code = sqlite3_extended_errcode(db) & 0xff;
  if (code == SQLITE_FULL || code == SQLITE_IOERR) {
    return "; is the disk full? The run lost nothing that was committed: free space and resume it with "
           "`revolvec evolve --resume RUN`";
  }
  return "";
}

[[noreturn]] void fail(sqlite3* db, std::string_view what, std::string_view sql) {
  throw DbError(fmt::format("database error: {} ({}){}{}", sqlite3_errmsg(db), what,
                            sql.empty() ? "" : fmt::format(" in `{}`", sql), hint(db)));
}

}  // namespace

Statement::Statement(sqlite3* db, std::string_view sql) : db_(db), sql_(sql) {
  if (sqlite3_prepare_v2(db, sql_.c_str(), static_cast<int>(sql_.size()), &stmt_, nullptr) !=
      SQLITE_OK) {
    fail(db, "prepare", sql_);
  }
}

Statement::Statement(Statement&& o) noexcept
    : db_(o.db_), stmt_(std::exchange(o.stmt_, nullptr)), sql_(std::move(o.sql_)) {}

Statement::~Statement() { sqlite3_finalize(stmt_); }

Statement& Statement::bind(int index, const DbValue& value) {
  int rc = SQLITE_OK;
  if (std::holds_alternative<std::monostate>(value)) {
    rc = sqlite3_bind_null(stmt_, index);
  } else if (auto* i = std::get_if<int64_t>(&value)) {
    rc = sqlite3_bind_int64(stmt_, index, *i);
  } else if (auto* d = std::get_if<double>(&value)) {
    rc = sqlite3_bind_double(stmt_, index, *d);
  } else {
    const std::string& s = std::get<std::string>(value);
    rc = sqlite3_bind_text(stmt_, index, s.data(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
  }
  if (rc != SQLITE_OK) fail(db_, fmt::format("bind parameter {}", index), sql_);
  return *this;
}

Statement& Statement::bind_all(const std::vector<DbValue>& values) {
  for (std::size_t i = 0; i < values.size(); ++i) bind(static_cast<int>(i + 1), values[i]);
  return *this;
}

bool Statement::step() {
  int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  fail(db_, "step", sql_);
}

void Statement::run() {
  while (step()) {
  }
}

bool Statement::is_null(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
int64_t Statement::integer(int col) const { return sqlite3_column_int64(stmt_, col); }
double Statement::real(int col) const { return sqlite3_column_double(stmt_, col); }

std::string Statement::text(int col) const {
  const unsigned char* p = sqlite3_column_text(stmt_, col);
  if (!p) return {};
  return std::string(reinterpret_cast<const char*>(p),
                     static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col)));
}

std::optional<double> Statement::optional_real(int col) const {
  if (is_null(col)) return std::nullopt;
  return real(col);
}

std::optional<int64_t> Statement::optional_integer(int col) const {
  if (is_null(col)) return std::nullopt;
  return integer(col);
}

Database Database::open(const std::string& path, bool create) {
  sqlite3* db = nullptr;
  int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0) | SQLITE_OPEN_FULLMUTEX;
  if (sqlite3_open_v2(path.c_str(), &db, flags, nullptr) != SQLITE_OK) {
    std::string message = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw DbError(fmt::format("cannot open the run database {}: {}", path, message));
  }
  Database d(db, path);
  sqlite3_busy_timeout(db, 10000);
  d.exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL; PRAGMA foreign_keys=ON;");
  return d;
}

Database::Database(Database&& o) noexcept
    : db_(std::exchange(o.db_, nullptr)), path_(std::move(o.path_)), depth_(o.depth_), mutex_(std::move(o.mutex_)) {}

Database& Database::operator=(Database&& o) noexcept {
  if (this != &o) {
    sqlite3_close(db_);
    db_ = std::exchange(o.db_, nullptr);
    path_ = std::move(o.path_);
    depth_ = o.depth_;
    mutex_ = std::move(o.mutex_);
  }
  return *this;
}

Database::~Database() { sqlite3_close(db_); }

Statement Database::prepare(std::string_view sql) const { return Statement(db_, sql); }

void Database::exec(std::string_view sql) const {
  std::string text(sql);
  char* error = nullptr;
  if (sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    std::string message = error ? error : sqlite3_errmsg(db_);
    sqlite3_free(error);
    throw DbError(fmt::format("database error: {} in `{}`{}", message, text, hint(db_)));
  }
}

void Database::transaction(const std::function<void()>& body) {
  std::unique_lock guard = lock();
  if (depth_ > 0) {
    ++depth_;
    try {
      body();
    } catch (...) {
      --depth_;
      throw;
    }
    --depth_;
    return;
  }
  exec("BEGIN IMMEDIATE");
  depth_ = 1;
  try {
    body();
    exec("COMMIT");
  } catch (...) {
    depth_ = 0;
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  depth_ = 0;
}

int64_t Database::last_insert_id() const { return sqlite3_last_insert_rowid(db_); }

}  // namespace rv::evo
