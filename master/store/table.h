// A table of the run store declared once: each column's name, SQL type, and
// how a row binds and reads it. The CREATE TABLE, the INSERT and the SELECT
// are made from that one list, so a new column is one line (and a migration
// step, migrations.h), never a renumbering of binds and reads.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

#include "master/store/sqlite.h"

namespace molecube {

template <typename Row>
struct Column {
  const char* name;
  const char* type;  // e.g. "INTEGER NOT NULL"
  std::function<void(Statement& statement, int index, const Row& row)> bind;   // index: 1-based
  std::function<void(const Statement& statement, int column, Row& row)> read;  // column: 0-based
};

// Columns of the usual kinds, from an accessor of the row's member:
// `[](auto& r) -> auto& { return r.result.fitness; }` (generic, so that it
// serves the const row of a bind and the row being read alike).
template <typename Row, typename Get>
Column<Row> RealColumn(const char* name, Get get, const char* type = "REAL NOT NULL") {
  return {name, type,
          [get](Statement& s, int i, const Row& r) {
            s.Bind(i, static_cast<double>(get(r)));
          },
          [get](const Statement& q, int c, Row& r) {
            get(r) = q.Real(c);
          }};
}
template <typename Row, typename Get>
Column<Row> IntColumn(const char* name, Get get, const char* type = "INTEGER NOT NULL") {
  return {name, type,
          [get](Statement& s, int i, const Row& r) {
            s.Bind(i, static_cast<int64_t>(get(r)));
          },
          [get](const Statement& q, int c, Row& r) {
            get(r) = static_cast<std::remove_reference_t<decltype(get(r))>>(q.Int(c));
          }};
}
template <typename Row, typename Get>
Column<Row> TextColumn(const char* name, Get get, const char* type = "TEXT NOT NULL") {
  return {name, type,
          [get](Statement& s, int i, const Row& r) {
            s.Bind(i, std::string_view(get(r)));
          },
          [get](const Statement& q, int c, Row& r) {
            get(r) = q.Text(c);
          }};
}
template <typename Row, typename Get>
Column<Row> BlobColumn(const char* name, Get get, const char* type = "BLOB NOT NULL") {
  return {name, type,
          [get](Statement& s, int i, const Row& r) {
            s.BindBlob(i, get(r));
          },
          [get](const Statement& q, int c, Row& r) {
            get(r) = q.Blob(c);
          }};
}
// NULL when the optional is empty.
template <typename Row, typename Get>
Column<Row> OptionalIntColumn(const char* name, Get get, const char* type = "INTEGER") {
  return {name, type,
          [get](Statement& s, int i, const Row& r) {
            if (get(r))
              s.Bind(i, static_cast<int64_t>(*get(r)));
            else
              s.BindNull(i);
          },
          [get](const Statement& q, int c, Row& r) {
            using Value = typename std::remove_reference_t<decltype(get(r))>::value_type;
            if (q.IsNull(c))
              get(r).reset();
            else
              get(r) = static_cast<Value>(q.Int(c));
          }};
}
template <typename Row, typename Get>
Column<Row> OptionalTextColumn(const char* name, Get get, const char* type = "TEXT") {
  return {name, type,
          [get](Statement& s, int i, const Row& r) {
            if (get(r))
              s.Bind(i, std::string_view(*get(r)));
            else
              s.BindNull(i);
          },
          [get](const Statement& q, int c, Row& r) {
            if (q.IsNull(c))
              get(r).reset();
            else
              get(r) = q.Text(c);
          }};
}

template <typename Row>
class Table {
 public:
  // constraints: what follows the columns in CREATE TABLE ("PRIMARY KEY (a, b)").
  Table(const char* name, std::vector<Column<Row>> columns, std::string constraints = "")
      : name_(name), columns_(std::move(columns)), constraints_(std::move(constraints)) {}

  const char* name() const { return name_; }

  // if_not_exists: for the tables that an older file may lack.
  std::string CreateSql(bool if_not_exists = false) const {
    std::string sql =
        fmt::format("CREATE TABLE {}{} (\n", if_not_exists ? "IF NOT EXISTS " : "", name_);
    for (size_t i = 0; i < columns_.size(); ++i) {
      sql += fmt::format("  {} {}{}\n", columns_[i].name, columns_[i].type,
                         i + 1 < columns_.size() || !constraints_.empty() ? "," : "");
    }
    if (!constraints_.empty())
      sql += "  " + constraints_ + "\n";
    return sql + ");\n";
  }
  std::string InsertSql() const {
    std::string names, marks;
    for (size_t i = 0; i < columns_.size(); ++i) {
      names += (i ? ", " : "") + std::string(columns_[i].name);
      marks += i ? ", ?" : "?";
    }
    return fmt::format("INSERT INTO {} ({}) VALUES ({})", name_, names, marks);
  }
  // "SELECT <every column> FROM <table> <tail>", tail e.g. "WHERE x = ? ORDER BY y".
  std::string SelectSql(const std::string& tail = "") const {
    std::string names;
    for (size_t i = 0; i < columns_.size(); ++i)
      names += (i ? ", " : "") + std::string(columns_[i].name);
    return fmt::format("SELECT {} FROM {} {}", names, name_, tail);
  }

  // Binds every column of `row` into an InsertSql() statement and runs it.
  void Insert(Statement& insert, const Row& row) const {
    for (size_t i = 0; i < columns_.size(); ++i)
      columns_[i].bind(insert, static_cast<int>(i) + 1, row);
    insert.Run();
  }
  // The current row of a SelectSql() statement.
  Row Read(const Statement& select) const {
    Row row{};
    for (size_t i = 0; i < columns_.size(); ++i)
      columns_[i].read(select, static_cast<int>(i), row);
    return row;
  }

 private:
  const char* name_;
  std::vector<Column<Row>> columns_;
  std::string constraints_;
};

}  // namespace molecube
