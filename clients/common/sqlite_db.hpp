#pragma once
// A small RAII layer over SQLite's C API for the recorder, the exporter and the replay of
// recordings. Errors throw std::runtime_error naming the database file and SQLite's message.

#include <sqlite3.h>

#include <cstdint>
#include <string>

namespace myofem::clients {

class Statement;

class Database {
 public:
  /// Opens (or with `create`, creates) `path`. @throws std::runtime_error.
  Database(const std::string& path, bool create);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  /// Runs one or more statements without results. @throws std::runtime_error.
  void exec(const std::string& sql);
  sqlite3* get() const { return db_; }
  const std::string& path() const { return path_; }

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
};

/// A prepared statement; bind by 1-based index, step, reset.
class Statement {
 public:
  Statement(Database& db, const std::string& sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int i, int64_t v);
  Statement& bind(int i, double v);
  Statement& bind(int i, const std::string& v);
  Statement& bind_blob(int i, const void* data, size_t bytes);
  /// Runs an insert or update to completion and resets. @throws std::runtime_error.
  void run();
  /// Steps a query: true while a row is available.
  bool next();
  int64_t integer(int col) const { return sqlite3_column_int64(s_, col); }
  double real(int col) const { return sqlite3_column_double(s_, col); }
  std::string text(int col) const;
  const void* blob(int col) const { return sqlite3_column_blob(s_, col); }
  size_t bytes(int col) const { return static_cast<size_t>(sqlite3_column_bytes(s_, col)); }
  bool is_null(int col) const { return sqlite3_column_type(s_, col) == SQLITE_NULL; }
  /// SQLITE_INTEGER, SQLITE_FLOAT, SQLITE_TEXT, SQLITE_BLOB or SQLITE_NULL.
  int type(int col) const { return sqlite3_column_type(s_, col); }

 private:
  Database& db_;
  sqlite3_stmt* s_ = nullptr;
};

}  // namespace myofem::clients
