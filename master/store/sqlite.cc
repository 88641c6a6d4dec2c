#include "master/store/sqlite.h"

#include <cctype>
#include <filesystem>

#include <fmt/format.h>
#include <unistd.h>

namespace molecube {

Database::Database(const std::string& path, int flags) : path_(path) {
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw StoreError(fmt::format("{}: cannot open: {}", path, message));
  }
  sqlite3_busy_timeout(db_, 10000);  // a reader and the writing master share the file
  sqlite3_extended_result_codes(db_, 1);
}

namespace {

// An SQLite URI's path (https://sqlite.org/uri.html): every byte but the
// unreserved ones and '/' percent-encoded.
std::string UriPath(const std::string& path) {
  std::string out;
  for (const unsigned char c : path) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '.' || c == '_' || c == '~')
      out += static_cast<char>(c);
    else
      out += fmt::format("%{:02X}", c);
  }
  return out;
}

}  // namespace

std::unique_ptr<Database> Database::OpenForReading(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path file = fs::absolute(path);
  const bool folder_writable = access(file.parent_path().c_str(), W_OK) == 0;
  if (folder_writable || fs::exists(file.string() + "-shm"))
    return std::make_unique<Database>(path, SQLITE_OPEN_READONLY);
  // Immutable would ignore a write-ahead log, and with it the latest writes.
  std::error_code ec;
  if (fs::file_size(file.string() + "-wal", ec) > 0 && !ec) {
    throw StoreError(fmt::format(
        "{}: its run.db-wal holds writes that SQLite can read only in a folder this user may "
        "write: copy the run dir somewhere writable, or have its owner close the run "
        "(molecube-master --resume) or copy it with sqlite3 run.db \".backup FILE\"",
        path));
  }
  auto db = std::make_unique<Database>("file:" + UriPath(file.string()) + "?immutable=1",
                                       SQLITE_OPEN_READONLY | SQLITE_OPEN_URI);
  db->path_ = path;
  return db;
}

std::unique_ptr<Database> Database::InMemoryCopyOf(const Database& source) {
  auto copy = std::make_unique<Database>(":memory:", SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  copy->path_ = source.path_;
  sqlite3_backup* backup = sqlite3_backup_init(copy->db_, "main", source.db_, "main");
  if (!backup)
    copy->Fail("cannot copy the database into memory");
  const int rc = sqlite3_backup_step(backup, -1);
  sqlite3_backup_finish(backup);
  if (rc != SQLITE_DONE)
    source.Fail("cannot copy the database into memory");
  return copy;
}

Database::~Database() {
  sqlite3_close(db_);
}

void Database::Fail(const std::string& what) const {
  throw StoreError(fmt::format("{}: {}: {}", path_, what, sqlite3_errmsg(db_)));
}

void Database::Execute(const std::string& sql) {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = error ? error : "unknown error";
    sqlite3_free(error);
    throw StoreError(fmt::format("{}: {}", path_, message));
  }
}

Statement::Statement(const Database& db, const std::string& sql) : db_(db) {
  if (sqlite3_prepare_v2(db.handle(), sql.c_str(), -1, &statement_, nullptr) != SQLITE_OK) {
    db.Fail("cannot prepare a query");
  }
}

Statement::~Statement() {
  sqlite3_finalize(statement_);
}

Statement& Statement::Bind(int index, int64_t value) {
  sqlite3_bind_int64(statement_, index, value);
  return *this;
}
Statement& Statement::Bind(int index, double value) {
  sqlite3_bind_double(statement_, index, value);
  return *this;
}
Statement& Statement::Bind(int index, std::string_view text) {
  sqlite3_bind_text(statement_, index, text.data(), static_cast<int>(text.size()),
                    SQLITE_TRANSIENT);
  return *this;
}
Statement& Statement::BindBlob(int index, std::string_view bytes) {
  sqlite3_bind_blob(statement_, index, bytes.data(), static_cast<int>(bytes.size()),
                    SQLITE_TRANSIENT);
  return *this;
}
Statement& Statement::BindNull(int index) {
  sqlite3_bind_null(statement_, index);
  return *this;
}

bool Statement::Step() {
  const int rc = sqlite3_step(statement_);
  if (rc == SQLITE_ROW)
    return true;
  if (rc == SQLITE_DONE)
    return false;
  db_.Fail("query failed");
}

void Statement::Run() {
  if (Step())
    db_.Fail("a statement returned rows unexpectedly");
  Reset();
}

void Statement::Reset() {
  sqlite3_reset(statement_);
  sqlite3_clear_bindings(statement_);
}

bool Statement::IsNull(int column) const {
  return sqlite3_column_type(statement_, column) == SQLITE_NULL;
}
int64_t Statement::Int(int column) const {
  return sqlite3_column_int64(statement_, column);
}
double Statement::Real(int column) const {
  return sqlite3_column_double(statement_, column);
}
std::string Statement::Text(int column) const {
  const unsigned char* text = sqlite3_column_text(statement_, column);
  return text ? std::string(reinterpret_cast<const char*>(text),
                            static_cast<size_t>(sqlite3_column_bytes(statement_, column)))
              : std::string();
}
std::string Statement::Blob(int column) const {
  const void* data = sqlite3_column_blob(statement_, column);
  return data ? std::string(static_cast<const char*>(data),
                            static_cast<size_t>(sqlite3_column_bytes(statement_, column)))
              : std::string();
}

Transaction::Transaction(Database& db) : db_(db) {
  db_.Execute("BEGIN IMMEDIATE");
}

Transaction::~Transaction() {
  if (!done_)
    sqlite3_exec(db_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void Transaction::Commit() {
  db_.Execute("COMMIT");
  done_ = true;
}

}  // namespace molecube
