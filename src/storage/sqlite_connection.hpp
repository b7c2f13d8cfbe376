#pragma once
// A thin RAII layer over the sqlite3 C API: one connection, prepared statements, and
// transactions that always start with BEGIN IMMEDIATE (taking the write lock up front is what
// keeps concurrent writers from failing with "database is locked": a deferred transaction that
// later upgrades to a writer gets SQLITE_BUSY without the busy handler ever being consulted).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace slamtune::storage::sqlite {

enum class Access { read_write, read_only };

// Reads of a large study (a step of a million trials) map the file instead of a pread per page:
// a third of an export's time went to those calls (perf, bench/read_scale.sh).
inline constexpr const char* kMapTheFile = "PRAGMA mmap_size=4294967296";

class Connection {
 public:
  // Opens (creating, unless read-only) the database file; ":memory:" for an in-memory database.
  // Read-only: SQLITE_OPEN_READONLY, the file must exist; every write fails.
  explicit Connection(const std::string& path, Access access = Access::read_write);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  void exec(std::string_view sql);  // statements without results (may be several)
  sqlite3* handle() { return db_; }
  std::int64_t last_insert_rowid() const;
  int changes() const;

 private:
  sqlite3* db_ = nullptr;
};

class Statement {
 public:
  Statement(Connection& connection, std::string_view sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view value);
  Statement& bind(int index, const std::string& value) {
    return bind(index, std::string_view(value));
  }
  Statement& bind(int index, const char* value) { return bind(index, std::string_view(value)); }
  Statement& bind_null(int index);
  template <class T>
  Statement& bind(int index, const std::optional<T>& value) {
    return value ? bind(index, *value) : bind_null(index);
  }

  // Advances to the next row; false when done. Throws on error (after the busy timeout).
  bool step();
  void run() { step(); }  // for statements without results
  void reset();

  bool is_null(int column) const;
  std::int64_t int64(int column) const;
  double real(int column) const;
  std::string text(int column) const;
  // The same text without a copy, valid until the next step() or reset().
  std::string_view text_view(int column) const;
  std::optional<std::int64_t> optional_int64(int column) const;
  std::optional<double> optional_real(int column) const;

 private:
  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
};

// BEGIN IMMEDIATE ... COMMIT; rolls back if destroyed before commit().
class WriteTransaction {
 public:
  explicit WriteTransaction(Connection& connection);
  ~WriteTransaction();
  WriteTransaction(const WriteTransaction&) = delete;
  WriteTransaction& operator=(const WriteTransaction&) = delete;
  void commit();

 private:
  Connection& connection_;
  bool open_ = true;
};

// BEGIN (deferred) ... COMMIT around several reads, so they see one snapshot; a reader in WAL
// mode never blocks the writer, nor is blocked by it.
class ReadTransaction {
 public:
  explicit ReadTransaction(Connection& connection);
  ~ReadTransaction();
  ReadTransaction(const ReadTransaction&) = delete;
  ReadTransaction& operator=(const ReadTransaction&) = delete;

 private:
  Connection& connection_;
};

}  // namespace slamtune::storage::sqlite
