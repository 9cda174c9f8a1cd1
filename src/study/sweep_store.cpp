#include "tractionlab/study/sweep_store.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "tractionlab/io/error.hpp"
#include "tractionlab/sim/metrics.hpp"

namespace fs = std::filesystem;

namespace tl::sweep {

StoreKind parse_store(const std::string& s) {
  if (s == "folders") return StoreKind::Folders;
  if (s == "sqlite") return StoreKind::Sqlite;
  throw SweepError("--store " + s + ": unknown store (expected folders or sqlite)");
}

std::string shard_store_path(const std::string& out, long index, long count) {
  return (fs::path(out) / "store" / ("shard-" + std::to_string(index) + "-of-" + std::to_string(count) + ".sqlite")).string();
}

// ---- the pipe's encoding: status, error, then the metrics (a presence byte and 8 bytes each)
namespace {

void put_u32(std::string& o, std::uint32_t v) { o.append(reinterpret_cast<const char*>(&v), sizeof v); }
std::uint32_t get_u32(const std::string& s, std::size_t& at) {
  std::uint32_t v = 0;
  if (at + sizeof v > s.size()) throw std::runtime_error("a worker's result is truncated");
  std::memcpy(&v, s.data() + at, sizeof v);
  at += sizeof v;
  return v;
}
std::string get_str(const std::string& s, std::size_t& at) {
  const std::uint32_t n = get_u32(s, at);
  if (at + n > s.size()) throw std::runtime_error("a worker's result is truncated");
  std::string v = s.substr(at, n);
  at += n;
  return v;
}

}  // namespace

std::string encode_result(const StoredResult& r) {
  std::string o;
  put_u32(o, static_cast<std::uint32_t>(r.status.size()));
  o += r.status;
  put_u32(o, static_cast<std::uint32_t>(r.error.size()));
  o += r.error;
  put_u32(o, static_cast<std::uint32_t>(r.metrics.size()));
  for (const auto& m : r.metrics) {
    o += static_cast<char>(m ? 1 : 0);
    const double v = m ? *m : 0.0;
    o.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  return o;
}

StoredResult decode_result(const std::string& s) {
  StoredResult r;
  std::size_t at = 0;
  r.status = get_str(s, at);
  r.error = get_str(s, at);
  const std::uint32_t n = get_u32(s, at);
  if (at + n * 9ULL != s.size()) throw std::runtime_error("a worker's result has the wrong size");
  for (std::uint32_t i = 0; i < n; ++i) {
    const bool has = s[at] != 0;
    double v = 0.0;
    std::memcpy(&v, s.data() + at + 1, sizeof v);
    at += 9;
    r.metrics.push_back(has ? std::optional<double>(v) : std::nullopt);
  }
  return r;
}

// ---- SQLite
namespace {

std::string ident(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"') o += '"';
    o += c;
  }
  return o + "\"";
}

// The value columns' names: the key, unless it is a name the table already uses.
std::vector<std::string> value_column_names(const std::vector<std::string>& columns) {
  std::vector<std::string> reserved = {"pos", "id", "seed", "status", "error"};
  for (const auto& m : metric_names()) reserved.push_back(m);
  std::vector<std::string> out;
  for (const auto& c : columns)
    out.push_back(std::find(reserved.begin(), reserved.end(), c) == reserved.end() ? c : "value:" + c);
  return out;
}

class Stmt {
 public:
  Stmt() = default;
  Stmt(sqlite3* db, const std::string& sql, const std::string& path) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s_, nullptr) != SQLITE_OK) {
      const std::string msg = sqlite3_errmsg(db);
      const int rc = sqlite3_extended_errcode(db);
      if ((rc & 0xff) == SQLITE_BUSY || (rc & 0xff) == SQLITE_LOCKED) throw StoreBusy(path + ": locked by another process");
      throw SweepError(path + ": not a results store of this version (" + msg + ")");
    }
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(Stmt&& o) noexcept : s_(o.s_) { o.s_ = nullptr; }
  Stmt& operator=(Stmt&& o) noexcept {
    std::swap(s_, o.s_);
    return *this;
  }
  sqlite3_stmt* get() const { return s_; }

 private:
  sqlite3_stmt* s_ = nullptr;
};

[[noreturn]] void fail(sqlite3* db, const std::string& path, int rc, const std::string& what) {
  const std::string msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  if ((rc & 0xff) == SQLITE_BUSY || (rc & 0xff) == SQLITE_LOCKED)
    throw StoreBusy(path + ": locked by another process (another task of this shard still running?)");
  if ((rc & 0xff) == SQLITE_NOTADB || (rc & 0xff) == SQLITE_CORRUPT)
    throw SweepError(path + ": not a tractionlab sweep store (" + msg + "; expected a database written by sweep --store sqlite)");
  throw SweepError(path + ": " + what + " (" + msg + ")");
}

void exec(sqlite3* db, const std::string& path, const std::string& sql) {
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK) fail(db, path, sqlite3_extended_errcode(db), "cannot run '" + sql.substr(0, 40) + "'");
}

// The first column of the first row of sql as text ("" if no row).
std::string scalar(sqlite3* db, const std::string& path, const std::string& sql) {
  sqlite3_stmt* s = nullptr;
  int rc = sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr);
  if (rc != SQLITE_OK) fail(db, path, sqlite3_extended_errcode(db), "cannot read");
  rc = sqlite3_step(s);
  std::string out;
  if (rc == SQLITE_ROW) {
    const unsigned char* t = sqlite3_column_text(s, 0);
    if (t) out.assign(reinterpret_cast<const char*>(t), static_cast<std::size_t>(sqlite3_column_bytes(s, 0)));
  }
  sqlite3_finalize(s);
  if (rc != SQLITE_ROW && rc != SQLITE_DONE) fail(db, path, rc, "cannot read");
  return out;
}

// Open PATH (exclusive locking: one process at a time, no -shm file), check it is a
// sweep store holding this manifest; create its tables if it is new and `columns` given.
sqlite3* open_db(const std::string& path, const std::string& manifest, const std::vector<std::string>* columns) {
  sqlite3* db = nullptr;
  const int flags = SQLITE_OPEN_READWRITE | (columns ? SQLITE_OPEN_CREATE : 0) | SQLITE_OPEN_NOMUTEX;
  int rc = sqlite3_open_v2(path.c_str(), &db, flags, nullptr);
  if (rc != SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    sqlite3_close(db);
    throw SweepError(path + ": cannot open the results store (" + msg + ")");
  }
  try {
    sqlite3_extended_result_codes(db, 1);
    sqlite3_busy_timeout(db, 5000);
    exec(db, path, "PRAGMA locking_mode=EXCLUSIVE");
    const std::string app = scalar(db, path, "PRAGMA application_id");
    const std::string pages = scalar(db, path, "PRAGMA page_count");
    if (pages == "0" && columns) {  // a new file: this sweep's tables
      exec(db, path, "PRAGMA journal_mode=WAL");
      // One transaction: the file is this sweep's store entirely or not at all.
      std::string sql = "BEGIN; PRAGMA application_id=" + std::to_string(kStoreApplicationId) +
                        "; PRAGMA user_version=1; CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);"
                        " CREATE TABLE runs(pos INTEGER PRIMARY KEY, id TEXT NOT NULL, seed TEXT NOT NULL,"
                        " status TEXT NOT NULL, error TEXT NOT NULL";
      for (const auto& c : value_column_names(*columns)) sql += ", " + ident(c) + " TEXT";
      for (const auto& m : metric_names()) sql += ", " + ident(m);  // no type: doubles kept as stored (-0 too)
      sql += ");";
      exec(db, path, sql);
      sqlite3_stmt* s = nullptr;
      if (sqlite3_prepare_v2(db, "INSERT INTO meta VALUES('format', 'tractionlab-sweep-store/1'), ('manifest', ?)", -1, &s,
                             nullptr) != SQLITE_OK)
        fail(db, path, sqlite3_extended_errcode(db), "cannot write");
      sqlite3_bind_text(s, 1, manifest.data(), static_cast<int>(manifest.size()), SQLITE_TRANSIENT);
      rc = sqlite3_step(s);
      sqlite3_finalize(s);
      if (rc != SQLITE_DONE) fail(db, path, rc, "cannot write");
      exec(db, path, "COMMIT");
      return db;
    }
    if (app != std::to_string(kStoreApplicationId))
      throw SweepError(path + ": not a tractionlab sweep store (an SQLite database with application_id " + app +
                       ", expected " + std::to_string(kStoreApplicationId) + ")");
    if (scalar(db, path, "PRAGMA user_version") != "1")
      throw SweepError(path + ": a sweep store of another format version (expected user_version 1)");
    const std::string check = scalar(db, path, "PRAGMA quick_check");
    if (check != "ok") throw SweepError(path + ": the results store is corrupt (quick_check: " + check + ")");
    if (scalar(db, path, "SELECT value FROM meta WHERE key='manifest'") != manifest)
      throw SweepError(path + ": the results of another sweep (its manifest differs from this sweep's manifest.json); use another --out");
    if (columns) exec(db, path, "PRAGMA journal_mode=WAL");
    return db;
  } catch (...) {
    sqlite3_close(db);
    throw;
  }
}

}  // namespace

struct ShardStore::Impl {
  sqlite3* db = nullptr;
  Stmt done, put;
  std::size_t values = 0;
  // Rows are committed in batches (a commit is a write of the changed pages to the
  // WAL): at most kBatch rows or kBatchSeconds old. A crash loses the open batch
  // (those runs are redone on resume), never a committed row.
  std::size_t pending = 0;
  std::chrono::steady_clock::time_point since;
  static constexpr std::size_t kBatch = 256;
  static constexpr double kBatchSeconds = 0.5;
};

ShardStore::ShardStore(std::string path) : path_(std::move(path)), impl_(std::make_unique<Impl>()) {}

ShardStore::~ShardStore() {
  if (!impl_->db) return;
  try {
    flush();
  } catch (const std::exception& e) {
    std::cerr << "tractionlab sweep: " << e.what() << "\n";
  }
  impl_->done = Stmt();
  impl_->put = Stmt();
  // A finished store leaves WAL mode (checkpointed, no -wal file): a plain database
  // file that any SQLite reads, also from a read-only archive.
  sqlite3_exec(impl_->db, "PRAGMA journal_mode=DELETE", nullptr, nullptr, nullptr);
  sqlite3_close(impl_->db);
}

std::unique_ptr<ShardStore> ShardStore::open_existing(const std::string& path, const std::string& manifest) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return nullptr;
  if (!fs::is_regular_file(path, ec)) throw SweepError(path + ": not a results store (not a regular file)");
  std::unique_ptr<ShardStore> s(new ShardStore(path));
  s->impl_->db = open_db(path, manifest, nullptr);
  s->impl_->done = Stmt(s->impl_->db, "SELECT status FROM runs WHERE pos=?", path);
  return s;
}

std::unique_ptr<ShardStore> ShardStore::open_or_create(const std::string& path, const std::string& manifest,
                                                       const std::vector<std::string>& columns) {
  std::unique_ptr<ShardStore> s(new ShardStore(path));
  s->impl_->db = open_db(path, manifest, &columns);
  s->impl_->done = Stmt(s->impl_->db, "SELECT status FROM runs WHERE pos=?", path);
  std::string sql = "INSERT OR REPLACE INTO runs VALUES(?, ?, ?, ?, ?";
  for (std::size_t i = 0; i < columns.size() + metric_names().size(); ++i) sql += ", ?";
  s->impl_->put = Stmt(s->impl_->db, sql + ")", path);
  s->impl_->values = columns.size();
  return s;
}

bool ShardStore::done(std::size_t pos) {
  sqlite3_stmt* s = impl_->done.get();
  sqlite3_reset(s);
  sqlite3_bind_int64(s, 1, static_cast<sqlite3_int64>(pos));
  const int rc = sqlite3_step(s);
  bool out = false;
  if (rc == SQLITE_ROW) out = std::strcmp(reinterpret_cast<const char*>(sqlite3_column_text(s, 0)), "error") != 0;
  else if (rc != SQLITE_DONE) fail(impl_->db, path_, rc, "cannot read");
  sqlite3_reset(s);
  return out;
}

void ShardStore::flush() {
  if (!impl_->pending) return;
  impl_->pending = 0;
  if (sqlite3_exec(impl_->db, "COMMIT", nullptr, nullptr, nullptr) != SQLITE_OK)
    throw io::IoError(path_ + ": cannot commit the results (" + sqlite3_errmsg(impl_->db) + ")");
}

void ShardStore::put(std::size_t pos, const RunSpec& run, const StoredResult& r) {
  if (!impl_->put.get()) throw std::logic_error("ShardStore::put on a store opened for reading");
  if (!impl_->pending) {
    if (sqlite3_exec(impl_->db, "BEGIN", nullptr, nullptr, nullptr) != SQLITE_OK)
      throw io::IoError(path_ + ": cannot write (" + sqlite3_errmsg(impl_->db) + ")");
    impl_->since = std::chrono::steady_clock::now();
  }
  sqlite3_stmt* s = impl_->put.get();
  sqlite3_reset(s);
  sqlite3_clear_bindings(s);
  int k = 1;
  const std::string seed = std::to_string(run.seed);
  sqlite3_bind_int64(s, k++, static_cast<sqlite3_int64>(pos));
  sqlite3_bind_text(s, k++, run.id.data(), static_cast<int>(run.id.size()), SQLITE_STATIC);
  sqlite3_bind_text(s, k++, seed.data(), static_cast<int>(seed.size()), SQLITE_STATIC);
  sqlite3_bind_text(s, k++, r.status.data(), static_cast<int>(r.status.size()), SQLITE_STATIC);
  sqlite3_bind_text(s, k++, r.error.data(), static_cast<int>(r.error.size()), SQLITE_STATIC);
  for (std::size_t i = 0; i < impl_->values; ++i) {
    if (i < run.values.size())
      sqlite3_bind_text(s, k, run.values[i].second.data(), static_cast<int>(run.values[i].second.size()), SQLITE_STATIC);
    ++k;
  }
  for (std::size_t i = 0; i < metric_names().size(); ++i) {
    if (i < r.metrics.size() && r.metrics[i]) sqlite3_bind_double(s, k, *r.metrics[i]);
    ++k;
  }
  const int rc = sqlite3_step(s);
  sqlite3_reset(s);
  if (rc != SQLITE_DONE) {
    const std::string msg = sqlite3_errmsg(impl_->db);
    throw io::IoError(path_ + ": cannot record run " + run.id + " (" + msg + ")");
  }
  ++impl_->pending;
  if (impl_->pending >= Impl::kBatch ||
      std::chrono::duration<double>(std::chrono::steady_clock::now() - impl_->since).count() >= Impl::kBatchSeconds)
    flush();
}

// ---- reading every shard database of a sweep
namespace {

struct Cursor {
  std::string path;
  sqlite3* db = nullptr;
  Stmt select;
  bool valid = false;  // a row is current
  std::size_t pos = 0;
};

void step(Cursor& c) {
  const int rc = sqlite3_step(c.select.get());
  if (rc == SQLITE_ROW) {
    c.valid = true;
    c.pos = static_cast<std::size_t>(sqlite3_column_int64(c.select.get(), 0));
  } else if (rc == SQLITE_DONE) {
    c.valid = false;
  } else {
    fail(c.db, c.path, rc, "cannot read");
  }
}

std::string text_col(sqlite3_stmt* s, int i) {
  const unsigned char* t = sqlite3_column_text(s, i);
  return t ? std::string(reinterpret_cast<const char*>(t), static_cast<std::size_t>(sqlite3_column_bytes(s, i))) : std::string();
}

}  // namespace

struct StoreReader::Impl {
  std::vector<std::unique_ptr<Cursor>> cursors;
};

StoreReader::StoreReader(const std::vector<std::string>& dirs, const std::string& manifest) : impl_(std::make_unique<Impl>()) {
  std::string sql = "SELECT pos, id, status, error";
  for (const auto& m : metric_names()) sql += ", " + ident(m);
  sql += " FROM runs ORDER BY pos";
  for (const auto& d : dirs) {
    const fs::path sd = fs::path(d) / "store";
    std::error_code ec;
    if (!fs::is_directory(sd, ec)) continue;
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(sd, ec))
      if (e.path().extension() == ".sqlite") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      auto c = std::make_unique<Cursor>();
      c->path = f;
      try {
        c->db = open_db(f, manifest, nullptr);
        c->select = Stmt(c->db, sql, f);
        step(*c);
      } catch (const StoreBusy& e) {
        std::cerr << "warning: " << e.what() << ": its runs count as missing\n";
        if (c->db) sqlite3_close(c->db);
        continue;
      }
      impl_->cursors.push_back(std::move(c));
    }
  }
}

StoreReader::~StoreReader() {
  for (auto& c : impl_->cursors) {
    c->select = Stmt();
    sqlite3_close(c->db);
  }
}

std::size_t StoreReader::databases() const { return impl_->cursors.size(); }

void StoreReader::rewind() {
  for (auto& c : impl_->cursors) {
    sqlite3_reset(c->select.get());
    step(*c);
  }
}

std::optional<StoredResult> StoreReader::get(std::size_t pos, const std::string& id) {
  std::optional<StoredResult> error;
  for (auto& c : impl_->cursors) {
    while (c->valid && c->pos < pos) step(*c);
    if (!c->valid || c->pos != pos) continue;
    sqlite3_stmt* s = c->select.get();
    StoredResult r;
    const std::string row_id = text_col(s, 1);
    r.status = text_col(s, 2);
    r.error = text_col(s, 3);
    if (row_id != id) {
      r.status = "error";
      r.error = c->path + ": the row of run " + row_id + " at position " + std::to_string(pos) + ", not of " + id;
    } else {
      for (std::size_t i = 0; i < metric_names().size(); ++i) {
        const int col = static_cast<int>(4 + i);
        r.metrics.push_back(sqlite3_column_type(s, col) == SQLITE_NULL ? std::nullopt
                                                                       : std::optional<double>(sqlite3_column_double(s, col)));
      }
    }
    if (r.status != "error") return r;
    if (!error) error = std::move(r);
  }
  return error;
}

}  // namespace tl::sweep
