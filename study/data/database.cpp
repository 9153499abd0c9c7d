#include "study/data/database.h"

#include <sqlite3.h>

#include <utility>

namespace dc::study::db {

std::string DbError::str() const {
  return message + " (" + sqlite3_errstr(primaryCode()) + ", SQLite code " + std::to_string(code) +
         ")";
}

Database::Database(Database&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)), path_(std::move(other.path_)) {}

Database& Database::operator=(Database&& other) noexcept {
  if (this != &other) {
    if (db_) sqlite3_close_v2(db_);
    db_ = std::exchange(other.db_, nullptr);
    path_ = std::move(other.path_);
  }
  return *this;
}

Database::~Database() {
  if (db_) sqlite3_close_v2(db_);
}

namespace {

// file: URI of a path, with the characters that URIs give a meaning percent-encoded.
std::string fileUri(const std::string& path) {
  // An absolute path gets an empty authority ("file:///..."), so "//x" cannot read as a host.
  std::string uri = !path.empty() && path.front() == '/' ? "file://" : "file:";
  for (char c : path) {
    if (c == '%' || c == '?' || c == '#') {
      static const char* kHex = "0123456789ABCDEF";
      const auto u = static_cast<unsigned char>(c);
      uri += '%';
      uri += kHex[u >> 4];
      uri += kHex[u & 15];
    } else {
      uri += c;
    }
  }
  return uri;
}

}  // namespace

DbResult<Database> Database::open(const std::string& path, OpenMode mode) {
  int flags = SQLITE_OPEN_NOMUTEX;
  std::string name = path;
  switch (mode) {
    case OpenMode::kReadOnly:
      flags |= SQLITE_OPEN_READONLY;
      break;
    case OpenMode::kReadOnlyImmutable:
      flags |= SQLITE_OPEN_READONLY | SQLITE_OPEN_URI;
      name = fileUri(path) + "?immutable=1";
      break;
    case OpenMode::kReadWrite:
      flags |= SQLITE_OPEN_READWRITE;
      break;
    case OpenMode::kReadWriteCreate:
      flags |= SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
      break;
  }
  Database d;
  d.path_ = path;
  const int rc = sqlite3_open_v2(name.c_str(), &d.db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    DbError e{rc, "cannot open database"};
    if (d.db_) e = d.lastError("cannot open database");
    return std::unexpected(e);
  }
  sqlite3_extended_result_codes(d.db_, 1);
  return d;
}

DbError Database::lastError(std::string_view what) const {
  const int code = db_ ? sqlite3_extended_errcode(db_) : SQLITE_MISUSE;
  std::string msg(what);
  if (db_) msg += std::string(": ") + sqlite3_errmsg(db_);
  return DbError{code, msg};
}

DbResult<void> Database::exec(std::string_view sql) {
  char* err = nullptr;
  const std::string s(sql);
  const int rc = sqlite3_exec(db_, s.c_str(), nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    DbError e{sqlite3_extended_errcode(db_), err ? err : sqlite3_errstr(rc)};
    sqlite3_free(err);
    return std::unexpected(e);
  }
  return {};
}

DbResult<Statement> Database::prepare(std::string_view sql) {
  sqlite3_stmt* stmt = nullptr;
  const int rc = sqlite3_prepare_v2(db_, sql.data(), static_cast<int>(sql.size()), &stmt, nullptr);
  if (rc != SQLITE_OK) return std::unexpected(lastError("cannot prepare statement"));
  return Statement(db_, stmt);
}

DbResult<std::optional<std::string>> Database::queryText(std::string_view sql) {
  auto st = prepare(sql);
  if (!st) return std::unexpected(st.error());
  auto row = st->step();
  if (!row) return std::unexpected(row.error());
  if (!*row || st->isNull(0)) return std::optional<std::string>{};
  return std::optional<std::string>(st->getText(0));
}

std::int64_t Database::lastInsertRowId() const {
  return sqlite3_last_insert_rowid(db_);
}

bool Database::readOnly() const {
  return sqlite3_db_readonly(db_, "main") == 1;
}

Statement::Statement(Statement&& other) noexcept
    : db_(other.db_), stmt_(std::exchange(other.stmt_, nullptr)) {}

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    if (stmt_) sqlite3_finalize(stmt_);
    db_ = other.db_;
    stmt_ = std::exchange(other.stmt_, nullptr);
  }
  return *this;
}

Statement::~Statement() {
  if (stmt_) sqlite3_finalize(stmt_);
}

DbResult<void> Statement::check(int rc, std::string_view what) const {
  if (rc == SQLITE_OK) return {};
  return std::unexpected(
      DbError{sqlite3_extended_errcode(db_), std::string(what) + ": " + sqlite3_errmsg(db_)});
}

DbResult<void> Statement::bind(int index, std::int64_t value) {
  return check(sqlite3_bind_int64(stmt_, index, value), "cannot bind parameter");
}

DbResult<void> Statement::bind(int index, double value) {
  return check(sqlite3_bind_double(stmt_, index, value), "cannot bind parameter");
}

DbResult<void> Statement::bind(int index, std::string_view value) {
  return check(
      sqlite3_bind_text64(stmt_, index, value.data(), value.size(), SQLITE_TRANSIENT, SQLITE_UTF8),
      "cannot bind parameter");
}

DbResult<void> Statement::bindBlob(int index, std::span<const std::byte> bytes) {
  // A zero-length blob still binds as a blob, not NULL.
  static const std::byte kEmpty{};
  const void* p = bytes.empty() ? &kEmpty : bytes.data();
  return check(sqlite3_bind_blob64(stmt_, index, p, bytes.size(), SQLITE_TRANSIENT),
               "cannot bind parameter");
}

DbResult<void> Statement::bindNull(int index) {
  return check(sqlite3_bind_null(stmt_, index), "cannot bind parameter");
}

DbResult<void> Statement::bindColumn(int index, const Statement& from, int column) {
  return check(sqlite3_bind_value(stmt_, index, sqlite3_column_value(from.stmt_, column)),
               "cannot bind parameter");
}

int Statement::columnCount() const {
  return sqlite3_column_count(stmt_);
}

DbResult<bool> Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  return std::unexpected(DbError{sqlite3_extended_errcode(db_),
                                 std::string("statement failed: ") + sqlite3_errmsg(db_)});
}

DbResult<void> Statement::run() {
  auto r = step();
  if (!r) return std::unexpected(r.error());
  sqlite3_reset(stmt_);
  return {};
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

bool Statement::isNull(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}

std::int64_t Statement::getInt64(int column) const {
  return sqlite3_column_int64(stmt_, column);
}

double Statement::getDouble(int column) const {
  return sqlite3_column_double(stmt_, column);
}

std::string Statement::getText(int column) const {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, column));
  const int n = sqlite3_column_bytes(stmt_, column);
  return p ? std::string(p, static_cast<std::size_t>(n)) : std::string();
}

std::vector<std::byte> Statement::getBlob(int column) const {
  const auto* p = static_cast<const std::byte*>(sqlite3_column_blob(stmt_, column));
  const int n = sqlite3_column_bytes(stmt_, column);
  return p ? std::vector<std::byte>(p, p + n) : std::vector<std::byte>();
}

DbResult<Transaction> Transaction::begin(Database& db) {
  if (auto r = db.exec("BEGIN IMMEDIATE"); !r) {
    auto e = r.error();
    e.message = "cannot begin transaction: " + e.message;
    return std::unexpected(e);
  }
  return Transaction(&db);
}

Transaction::Transaction(Transaction&& other) noexcept : db_(std::exchange(other.db_, nullptr)) {}

Transaction::~Transaction() {
  if (!db_) return;
  // A failed COMMIT may already have rolled back; then ROLLBACK fails harmlessly.
  if (sqlite3_get_autocommit(db_->handle()) == 0) {
    sqlite3_exec(db_->handle(), "ROLLBACK", nullptr, nullptr, nullptr);
  }
}

DbResult<void> Transaction::commit() {
  if (!db_) return std::unexpected(DbError{SQLITE_MISUSE, "transaction already finished"});
  auto r = db_->exec("COMMIT");
  if (!r) {
    auto e = r.error();
    e.message = "cannot commit: " + e.message;
    return std::unexpected(e);  // the destructor rolls back
  }
  db_ = nullptr;
  return {};
}

}  // namespace dc::study::db
