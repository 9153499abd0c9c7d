// The RAII SQLite layer: bound values round-trip, transactions roll back unless committed,
// errors carry SQLite's codes.
#include "study/data/database.h"

#include <sqlite3.h>

#include <gtest/gtest.h>

namespace dc::study::db {
namespace {

Database memory() {
  auto d = Database::open(":memory:", OpenMode::kReadWriteCreate);
  EXPECT_TRUE(d.has_value());
  EXPECT_TRUE(d->exec("CREATE TABLE t (id INTEGER PRIMARY KEY, s TEXT UNIQUE, x REAL, b BLOB)"));
  return std::move(*d);
}

TEST(Database, BoundTextIsStoredVerbatim) {
  // Quotes, semicolons, SQL and unicode in a bound value are data, never SQL.
  Database d = memory();
  const std::string nasty = "Robert'); DROP TABLE t;-- \"ü\" /\\ 名前";
  auto ins = d.prepare("INSERT INTO t (s, x) VALUES (?, ?)");
  ASSERT_TRUE(ins);
  ASSERT_TRUE(ins->bindAll(nasty, 2.5));
  ASSERT_TRUE(ins->run());
  auto q = d.prepare("SELECT s, x FROM t");
  ASSERT_TRUE(q);
  auto row = q->step();
  ASSERT_TRUE(row && *row);
  EXPECT_EQ(q->getText(0), nasty);
  EXPECT_EQ(q->getDouble(1), 2.5);
}

TEST(Database, EmptyBlobIsNotNull) {
  // A zero-length blob stays a blob (frame timing of a one-frame trial).
  Database d = memory();
  auto ins = d.prepare("INSERT INTO t (b) VALUES (?)");
  ASSERT_TRUE(ins);
  ASSERT_TRUE(ins->bindBlob(1, {}));
  ASSERT_TRUE(ins->run());
  auto n = d.queryText("SELECT count(*) FROM t WHERE b IS NOT NULL");
  ASSERT_TRUE(n);
  EXPECT_EQ(n->value(), "1");
}

TEST(Database, TransactionRollsBackUnlessCommitted) {
  // The destructor of an uncommitted transaction undoes its writes; a committed one stays.
  Database d = memory();
  {
    auto tx = Transaction::begin(d);
    ASSERT_TRUE(tx);
    ASSERT_TRUE(d.exec("INSERT INTO t (s) VALUES ('gone')"));
  }
  {
    auto tx = Transaction::begin(d);
    ASSERT_TRUE(tx);
    ASSERT_TRUE(d.exec("INSERT INTO t (s) VALUES ('kept')"));
    ASSERT_TRUE(tx->commit());
    EXPECT_FALSE(tx->commit());  // a second commit is refused, not a crash
  }
  auto n = d.queryText("SELECT group_concat(s) FROM t");
  ASSERT_TRUE(n);
  EXPECT_EQ(n->value(), "kept");
}

TEST(Database, ErrorsCarrySqliteCodes) {
  // A constraint violation reports SQLITE_CONSTRAINT_UNIQUE and names itself.
  Database d = memory();
  ASSERT_TRUE(d.exec("INSERT INTO t (s) VALUES ('a')"));
  auto ins = d.prepare("INSERT INTO t (s) VALUES (?)");
  ASSERT_TRUE(ins);
  ASSERT_TRUE(ins->bindAll(std::string("a")));
  auto r = ins->run();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, SQLITE_CONSTRAINT_UNIQUE);
  EXPECT_EQ(r.error().primaryCode(), SQLITE_CONSTRAINT);
  EXPECT_NE(r.error().str().find("UNIQUE"), std::string::npos) << r.error().str();
  auto bad = d.prepare("SELEC nonsense");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().primaryCode(), SQLITE_ERROR);
}

TEST(Database, ReadOnlyOpenCannotWrite) {
  // A database opened read-only says so and refuses writes with SQLITE_READONLY.
  const std::string path = ::testing::TempDir() + "dc_db_ro.sqlite";
  std::remove(path.c_str());
  {
    auto d = Database::open(path, OpenMode::kReadWriteCreate);
    ASSERT_TRUE(d);
    ASSERT_TRUE(d->exec("CREATE TABLE t (x)"));
  }
  auto d = Database::open(path, OpenMode::kReadOnly);
  ASSERT_TRUE(d);
  EXPECT_TRUE(d->readOnly());
  auto r = d->exec("INSERT INTO t VALUES (1)");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().primaryCode(), SQLITE_READONLY);
  std::remove(path.c_str());
}

TEST(Database, MissingFileInReadOnlyModeFails) {
  // Opening a file that is not there without create is an error, not a new empty database.
  auto d = Database::open(::testing::TempDir() + "dc_no_such_dir/x.sqlite", OpenMode::kReadOnly);
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error().primaryCode(), SQLITE_CANTOPEN);
}

}  // namespace
}  // namespace dc::study::db
