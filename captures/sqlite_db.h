// A thin RAII layer over SQLite for the capture file: a connection and prepared statements
// whose failures come back as errors naming the file and SQLite's own message, never aborts,
// since a capture is user input and may be damaged in any way.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <string>
#include <vector>

#include "core/result.h"

namespace cs {

class SqliteStatement;

class SqliteDb {
public:
    SqliteDb() = default;
    ~SqliteDb();
    SqliteDb(SqliteDb&& other) noexcept;
    SqliteDb& operator=(SqliteDb&& other) noexcept;
    SqliteDb(const SqliteDb&) = delete;
    SqliteDb& operator=(const SqliteDb&) = delete;

    // `uri` is a path (an SQLite URI with SQLITE_OPEN_URI in `flags`); `flags` SQLITE_OPEN_*. `label` names the file in errors.
    static Result<SqliteDb> open(const std::string& uri, int flags, const std::string& label);
    // An in-memory database holding a copy of `bytes` (sqlite3_deserialize), read-only: what
    // the fuzz target and tests of the reader use, with no file system involved.
    static Result<SqliteDb> from_bytes(const uint8_t* bytes, size_t size, const std::string& label);

    Status exec(const std::string& sql);
    Result<SqliteStatement> prepare(const std::string& sql);
    // The value of a `PRAGMA name` that returns one integer.
    Result<int64_t> pragma_int(const std::string& name);

    sqlite3* handle() const { return db_; }
    const std::string& label() const { return label_; }
    // "FILE: what: SQLite's message" for the last failure on this connection.
    Error error(const std::string& what) const;

private:
    sqlite3* db_ = nullptr;
    std::string label_;
};

class SqliteStatement {
public:
    SqliteStatement(const SqliteDb& db, sqlite3_stmt* stmt) : db_(&db), stmt_(stmt) {}
    ~SqliteStatement();
    SqliteStatement(SqliteStatement&& other) noexcept : db_(other.db_), stmt_(other.stmt_) { other.stmt_ = nullptr; }
    SqliteStatement(const SqliteStatement&) = delete;
    SqliteStatement& operator=(const SqliteStatement&) = delete;
    SqliteStatement& operator=(SqliteStatement&&) = delete;

    // Binds by 1-based position.
    SqliteStatement& bind(int i, int64_t v);
    SqliteStatement& bind(int i, double v);
    SqliteStatement& bind(int i, const std::string& v);
    SqliteStatement& bind_blob(int i, const void* data, size_t size);
    SqliteStatement& bind_null(int i);

    // Steps once: true when a row is there, false when done; an error otherwise.
    Result<bool> step();
    // Steps to completion (for INSERT/UPDATE), then resets for reuse.
    Status run();
    void reset();

    int column_type(int i) const { return sqlite3_column_type(stmt_, i); }
    int64_t column_int(int i) const { return sqlite3_column_int64(stmt_, i); }
    double column_double(int i) const { return sqlite3_column_double(stmt_, i); }
    std::string column_text(int i) const;
    std::vector<uint8_t> column_blob(int i) const;

private:
    const SqliteDb* db_;
    sqlite3_stmt* stmt_;
};

// One transaction: begins on creation, rolls back on destruction unless committed.
class SqliteTransaction {
public:
    static Result<SqliteTransaction> begin(SqliteDb& db);
    ~SqliteTransaction();
    SqliteTransaction(SqliteTransaction&& other) noexcept : db_(other.db_) { other.db_ = nullptr; }
    SqliteTransaction(const SqliteTransaction&) = delete;
    SqliteTransaction& operator=(const SqliteTransaction&) = delete;
    SqliteTransaction& operator=(SqliteTransaction&&) = delete;
    Status commit();

private:
    explicit SqliteTransaction(SqliteDb& db) : db_(&db) {}
    SqliteDb* db_;
};

}  // namespace cs
