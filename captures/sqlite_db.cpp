#include "captures/sqlite_db.h"

#include <cstring>
#include <utility>

namespace cs {

SqliteDb::~SqliteDb() {
    if (db_) sqlite3_close_v2(db_);
}

SqliteDb::SqliteDb(SqliteDb&& other) noexcept : db_(other.db_), label_(std::move(other.label_)) { other.db_ = nullptr; }

SqliteDb& SqliteDb::operator=(SqliteDb&& other) noexcept {
    if (this != &other) {
        if (db_) sqlite3_close_v2(db_);
        db_ = std::exchange(other.db_, nullptr);
        label_ = std::move(other.label_);
    }
    return *this;
}

Error SqliteDb::error(const std::string& what) const {
    const char* message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    return make_error(label_ + ": " + what + ": " + message);
}

Result<SqliteDb> SqliteDb::open(const std::string& uri, int flags, const std::string& label) {
    SqliteDb db;
    db.label_ = label;
    const int rc = sqlite3_open_v2(uri.c_str(), &db.db_, flags, nullptr);
    if (rc != SQLITE_OK) return db.error("cannot open");
    // Damaged files must fail with an error, never by reading memory they do not own.
    sqlite3_db_config(db.db_, SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
    sqlite3_extended_result_codes(db.db_, 1);
    return db;
}

Result<SqliteDb> SqliteDb::from_bytes(const uint8_t* bytes, size_t size, const std::string& label) {
    auto db = open(":memory:", SQLITE_OPEN_READWRITE, label);
    if (!db) return db.error();
    // sqlite3_deserialize takes ownership of a buffer from sqlite3_malloc64.
    auto* copy = static_cast<unsigned char*>(sqlite3_malloc64(size ? size : 1));
    if (!copy) return make_error(label + ": out of memory");
    if (size) std::memcpy(copy, bytes, size);
    const int rc = sqlite3_deserialize(db->handle(), "main", copy, sqlite3_int64(size), sqlite3_int64(size),
                                       SQLITE_DESERIALIZE_FREEONCLOSE | SQLITE_DESERIALIZE_READONLY);
    if (rc != SQLITE_OK) return db->error("cannot read");
    return db;
}

Status SqliteDb::exec(const std::string& sql) {
    char* message = nullptr;
    const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message);
    if (rc == SQLITE_OK) return ok_status();
    std::string text = message ? message : sqlite3_errstr(rc);
    sqlite3_free(message);
    return make_error(label_ + ": " + text);
}

Result<SqliteStatement> SqliteDb::prepare(const std::string& sql) {
    sqlite3_stmt* stmt = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), int(sql.size()), &stmt, nullptr) != SQLITE_OK) return error("reading");
    return SqliteStatement(*this, stmt);
}

Result<int64_t> SqliteDb::pragma_int(const std::string& name) {
    auto stmt = prepare("PRAGMA " + name);
    if (!stmt) return stmt.error();
    auto row = stmt->step();
    if (!row) return row.error();
    if (!*row) return make_error(label_ + ": PRAGMA " + name + " returned nothing");
    return stmt->column_int(0);
}

SqliteStatement::~SqliteStatement() {
    if (stmt_) sqlite3_finalize(stmt_);
}

SqliteStatement& SqliteStatement::bind(int i, int64_t v) {
    sqlite3_bind_int64(stmt_, i, v);
    return *this;
}
SqliteStatement& SqliteStatement::bind(int i, double v) {
    sqlite3_bind_double(stmt_, i, v);
    return *this;
}
SqliteStatement& SqliteStatement::bind(int i, const std::string& v) {
    sqlite3_bind_text(stmt_, i, v.data(), int(v.size()), SQLITE_TRANSIENT);
    return *this;
}
SqliteStatement& SqliteStatement::bind_blob(int i, const void* data, size_t size) {
    sqlite3_bind_blob64(stmt_, i, size ? data : "", sqlite3_uint64(size), SQLITE_TRANSIENT);
    return *this;
}
SqliteStatement& SqliteStatement::bind_null(int i) {
    sqlite3_bind_null(stmt_, i);
    return *this;
}

Result<bool> SqliteStatement::step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    return db_->error("reading");
}

Status SqliteStatement::run() {
    for (;;) {
        auto row = step();
        if (!row) {
            reset();
            return row.error();
        }
        if (!*row) break;
    }
    reset();
    return ok_status();
}

void SqliteStatement::reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
}

std::string SqliteStatement::column_text(int i) const {
    const auto* text = sqlite3_column_text(stmt_, i);
    const int n = sqlite3_column_bytes(stmt_, i);
    return text ? std::string(reinterpret_cast<const char*>(text), size_t(n)) : std::string();
}

std::vector<uint8_t> SqliteStatement::column_blob(int i) const {
    const auto* data = static_cast<const uint8_t*>(sqlite3_column_blob(stmt_, i));
    const int n = sqlite3_column_bytes(stmt_, i);
    return data ? std::vector<uint8_t>(data, data + n) : std::vector<uint8_t>();
}

Result<SqliteTransaction> SqliteTransaction::begin(SqliteDb& db) {
    if (auto s = db.exec("BEGIN IMMEDIATE"); !s) return s.error();
    return SqliteTransaction(db);
}

SqliteTransaction::~SqliteTransaction() {
    if (db_) (void)db_->exec("ROLLBACK");
}

Status SqliteTransaction::commit() {
    SqliteDb* db = std::exchange(db_, nullptr);
    return db->exec("COMMIT");
}

}  // namespace cs
