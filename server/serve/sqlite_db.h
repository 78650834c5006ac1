#pragma once
// A thin RAII layer over the SQLite C API: one connection (Db) and prepared statements
// (Statement) with typed binds and columns. Not thread-safe by itself: the owner serialises
// access (JobStore holds a mutex). Errors are returned as text, never thrown.
#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace mcb::serve {

class Statement {
 public:
  Statement() = default;
  Statement(sqlite3* db, std::string_view sql);  // check ok() afterwards
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  bool ok() const { return stmt_ != nullptr; }
  // Binds are 1-based as in SQLite. Text is copied (SQLITE_TRANSIENT).
  Statement& Bind(int index, std::int64_t value);
  Statement& Bind(int index, std::string_view text);
  Statement& BindNull(int index);
  Statement& Bind(int index, const std::optional<std::string>& text);
  Statement& Bind(int index, const std::optional<std::int64_t>& value);

  // One step: true when a row is available (SQLITE_ROW); false when done or on error
  // (error() then tells which).
  bool Step();
  // Resets for re-use and clears the bindings.
  void Reset();
  // Runs to completion; false on error.
  bool Run();

  std::int64_t Int(int column) const;
  std::string Text(int column) const;
  bool IsNull(int column) const;
  std::optional<std::string> OptText(int column) const;
  std::optional<std::int64_t> OptInt(int column) const;

  // The last step's error, "" when none.
  const std::string& error() const { return error_; }

 private:
  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
  std::string error_;
};

class Db {
 public:
  // Opens (creating) the file. On failure returns nullopt with *error set.
  static std::optional<Db> Open(const std::string& path, std::string* error);
  Db(Db&& other) noexcept;
  Db& operator=(Db&& other) noexcept;
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;
  ~Db();

  sqlite3* handle() const { return db_; }
  // Runs one or more statements without results; false with *error set on failure.
  bool Exec(std::string_view sql, std::string* error) const;
  Statement Prepare(std::string_view sql) const { return Statement(db_, sql); }
  std::string LastError() const;
  std::int64_t Changes() const;

 private:
  explicit Db(sqlite3* db) : db_(db) {}
  sqlite3* db_ = nullptr;
};

}  // namespace mcb::serve
