// A thin RAII layer over the SQLite C API for the run store: a database, a
// prepared statement with typed binds and columns, and a transaction that
// rolls back unless committed. Errors throw StoreError with the database
// path and SQLite's message.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include <sqlite3.h>

namespace molecube {

class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Database {
 public:
  // flags: SQLITE_OPEN_READONLY or SQLITE_OPEN_READWRITE [| SQLITE_OPEN_CREATE].
  Database(const std::string& path, int flags);
  // A reader's connection, which never writes the file nor beside it: read
  // only, and immutable (no locks, no -shm) when nothing can be writing the
  // file: this user cannot write its folder and no -shm says that a writer
  // holds it in WAL mode. SQLite cannot open a WAL-mode file read-only in a
  // folder it cannot write otherwise (docs/run-store.md, "Reading a run dir").
  static std::unique_ptr<Database> OpenForReading(const std::string& path);
  // A writable copy in memory of `source` (for reading an older schema
  // through a migration without touching the file); path() stays the file's.
  static std::unique_ptr<Database> InMemoryCopyOf(const Database& source);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  void Execute(const std::string& sql);
  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }
  [[noreturn]] void Fail(const std::string& what) const;

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

class Statement {
 public:
  Statement(const Database& db, const std::string& sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Binds are 1-based, as in SQL.
  Statement& Bind(int index, int64_t value);
  Statement& Bind(int index, double value);
  Statement& Bind(int index, std::string_view text);
  Statement& BindBlob(int index, std::string_view bytes);
  Statement& BindNull(int index);
  // True while there is a row; false when done. Throws on errors.
  bool Step();
  // Step() that must finish (INSERT, UPDATE).
  void Run();
  void Reset();

  // Columns are 0-based, as in SQLite.
  bool IsNull(int column) const;
  int64_t Int(int column) const;
  double Real(int column) const;
  std::string Text(int column) const;
  std::string Blob(int column) const;

 private:
  const Database& db_;
  sqlite3_stmt* statement_ = nullptr;
};

class Transaction {
 public:
  explicit Transaction(Database& db);
  ~Transaction();  // rolls back unless committed
  void Commit();

 private:
  Database& db_;
  bool done_ = false;
};

}  // namespace molecube
