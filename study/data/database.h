// A thin RAII layer over SQLite in the style of SQLiteCpp: move-only connection, statement and
// transaction; bound parameters only; one error type carrying SQLite's code. No exceptions.
#pragma once

#include <cstdint>
#include <expected>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace dc::study::db {

// What SQLite said: its extended result code and its sentence (plus what we were doing).
struct DbError {
  int code = 0;         // extended result code (SQLITE_FULL, SQLITE_READONLY, ...)
  std::string message;  // sqlite3_errmsg, prefixed with the operation
  [[nodiscard]] int primaryCode() const { return code & 0xff; }
  [[nodiscard]] std::string str() const;  // "message (SQLITE_FULL)"
};

template <class T>
using DbResult = std::expected<T, DbError>;

// kReadOnlyImmutable: read-only through the URI parameter immutable=1: no locks and no -wal
// or -shm files (so it works on a read-only mount), for a file that no process is writing.
enum class OpenMode { kReadOnly, kReadOnlyImmutable, kReadWrite, kReadWriteCreate };

class Statement;

class Database {
 public:
  Database() = default;
  Database(Database&& other) noexcept;
  Database& operator=(Database&& other) noexcept;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  ~Database();

  // ":memory:" gives a private in-memory database (for tests).
  [[nodiscard]] static DbResult<Database> open(const std::string& path, OpenMode mode);

  // Runs SQL without parameters (schema, pragmas, BEGIN/COMMIT). Never for values.
  [[nodiscard]] DbResult<void> exec(std::string_view sql);
  [[nodiscard]] DbResult<Statement> prepare(std::string_view sql);
  // The first column of the first row of a parameterless query, as text (pragmas).
  [[nodiscard]] DbResult<std::optional<std::string>> queryText(std::string_view sql);

  [[nodiscard]] std::int64_t lastInsertRowId() const;
  [[nodiscard]] bool readOnly() const;  // the main database cannot be written
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] sqlite3* handle() const { return db_; }
  [[nodiscard]] DbError lastError(std::string_view what) const;

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

class Statement {
 public:
  Statement() = default;
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  // Parameters are 1-based as in SQLite. Text is bound as a copy (SQLITE_TRANSIENT).
  [[nodiscard]] DbResult<void> bind(int index, std::int64_t value);
  [[nodiscard]] DbResult<void> bind(int index, int value) {
    return bind(index, static_cast<std::int64_t>(value));
  }
  [[nodiscard]] DbResult<void> bind(int index, double value);
  [[nodiscard]] DbResult<void> bind(int index, std::string_view value);
  [[nodiscard]] DbResult<void> bind(int index, const char* value) {
    return bind(index, std::string_view(value));
  }
  [[nodiscard]] DbResult<void> bind(int index, const std::string& value) {
    return bind(index, std::string_view(value));
  }
  [[nodiscard]] DbResult<void> bindBlob(int index, std::span<const std::byte> bytes);
  [[nodiscard]] DbResult<void> bindNull(int index);
  // Binds column `column` of `from`'s current row as it is (type and value): copies rows.
  [[nodiscard]] DbResult<void> bindColumn(int index, const Statement& from, int column);
  template <class T>
  [[nodiscard]] DbResult<void> bind(int index, const std::optional<T>& value) {
    return value ? bind(index, *value) : bindNull(index);
  }

  // Binds each argument to parameters 1, 2, ... in order.
  template <class... Args>
  [[nodiscard]] DbResult<void> bindAll(const Args&... args) {
    int i = 0;
    DbResult<void> r;
    ((r = r ? bind(++i, args) : r), ...);
    return r;
  }

  // true: a row is ready; false: done.
  [[nodiscard]] DbResult<bool> step();
  // Steps a statement that must not return rows (INSERT, UPDATE).
  [[nodiscard]] DbResult<void> run();
  void reset();

  [[nodiscard]] int columnCount() const;
  [[nodiscard]] bool isNull(int column) const;
  [[nodiscard]] std::int64_t getInt64(int column) const;
  [[nodiscard]] double getDouble(int column) const;
  [[nodiscard]] std::string getText(int column) const;
  [[nodiscard]] std::vector<std::byte> getBlob(int column) const;

 private:
  friend class Database;
  Statement(sqlite3* db, sqlite3_stmt* stmt) : db_(db), stmt_(stmt) {}
  [[nodiscard]] DbResult<void> check(int rc, std::string_view what) const;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
};

// BEGIN IMMEDIATE on construction; ROLLBACK in the destructor unless committed. The
// destructor never throws and ignores rollback errors (the connection stays usable).
class Transaction {
 public:
  [[nodiscard]] static DbResult<Transaction> begin(Database& db);
  Transaction(Transaction&& other) noexcept;
  Transaction& operator=(Transaction&&) = delete;
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction();

  [[nodiscard]] DbResult<void> commit();

 private:
  explicit Transaction(Database* db) : db_(db) {}
  Database* db_ = nullptr;  // null once committed or rolled back
};

}  // namespace dc::study::db
