// Trajectories in JuPedSim's SQLite trajectory database, version 3, the
// layout written by jupedsim.SqliteTrajectoryWriter and read by
// jupedsim.Recording (the visualiser) and PedPy:
//   trajectory_data(frame, id, pos_x, pos_y[, ori_x, ori_y]), index frame_id_idx on (frame, id)
//   metadata(key, value)     version, fps, every_nth_frame, xmin, xmax, ymin, ymax (all as text)
//   geometry(hash, wkt)      unique index geometry_hash on hash
//   frame_data(frame, geometry_hash)  one row per frame
// Version 3 readers select the columns they use by name; the orientation
// columns (which version 2 required) are kept for the tools that draw them.
#include "throng/core/error.hpp"
#include "throng/core/hash.hpp"
#include "throng/output/trajectory_export.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string_view>

namespace throng::output {

namespace {

constexpr int kJupedsimDatabaseVersion = 3;
constexpr int kWktDecimals = 4;          // 0.1 mm, also for city-sized scenes hundreds of metres across
constexpr double kStandingSpeed = 1e-3;  // [m/s] below this the velocity says nothing about the heading

constexpr std::string_view kSchema = R"sql(
CREATE TABLE trajectory_data (
  frame INTEGER NOT NULL,
  id INTEGER NOT NULL,
  pos_x REAL NOT NULL,
  pos_y REAL NOT NULL,
  ori_x REAL NOT NULL,
  ori_y REAL NOT NULL);
CREATE TABLE metadata (key TEXT NOT NULL UNIQUE PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE geometry (hash INTEGER NOT NULL, wkt TEXT NOT NULL);
CREATE UNIQUE INDEX geometry_hash ON geometry(hash);
CREATE TABLE frame_data (frame INTEGER NOT NULL, geometry_hash INTEGER NOT NULL);
CREATE INDEX frame_id_idx ON trajectory_data(frame, id);
)sql";

// ---- WKT -------------------------------------------------------------------

void append_coordinate(std::string& out, double value) {
  char text[400];  // wider than any double in fixed notation
  const char* end = std::to_chars(text, text + sizeof text, value, std::chars_format::fixed, kWktDecimals).ptr;
  std::string_view printed(text, static_cast<std::size_t>(end - text));
  // "-0.0000" and "0.0000" are the same point: keep the WKT independent of rounding residues.
  if (printed.starts_with('-') && printed.find_first_not_of("-0.") == std::string_view::npos) printed.remove_prefix(1);
  out.append(printed);
}

// "(x y, x y, ..., x0 y0)": WKT rings repeat their first point at the end.
// `counter_clockwise` orients the ring as WKT's convention for shells (holes the other way).
void append_ring(std::string& out, const Polygon2& ring, bool counter_clockwise) {
  std::vector<Vec2> points = ring.vertices;
  if ((ring.signed_area() > 0) != counter_clockwise) std::reverse(points.begin(), points.end());
  points.push_back(points.front());
  out += '(';
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i > 0) out += ", ";
    append_coordinate(out, points[i].x());
    out += ' ';
    append_coordinate(out, points[i].y());
  }
  out += ')';
}

bool is_ring(const Polygon2& p) { return p.vertices.size() >= 3; }

// "((shell), (hole), ...)"
void append_polygon(std::string& out, const Polygon2& outer, const std::vector<Polygon2>& holes) {
  out += '(';
  append_ring(out, outer, true);
  for (const Polygon2& hole : holes) {
    if (!is_ring(hole)) continue;
    out += ", ";
    append_ring(out, hole, false);
  }
  out += ')';
}

// ---- SQLite helpers ----------------------------------------------------------

struct StatementDeleter {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using Statement = std::unique_ptr<sqlite3_stmt, StatementDeleter>;

struct DatabaseDeleter {
  void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
};
using Database = std::unique_ptr<sqlite3, DatabaseDeleter>;

// Shortest text that reads back as the same double ("10", "0.25", "-3.5e-05").
std::string number_text(double value) {
  char text[32];
  const char* end = std::to_chars(text, text + sizeof text, value).ptr;
  return std::string(text, static_cast<std::size_t>(end - text));
}

// A float position as the double SQLite stores, rounded to 0.1 mm (finer than
// a float resolves a few km from the origin) so that tools show 0.123 and not
// the float's binary expansion 0.12300000339746475.
double position_value(float v) { return std::round(static_cast<double>(v) * 1e4) / 1e4; }

// The orientation JuPedSim's version 2 stored: where the agent heads.
Vec2 heading(const TrajectorySample& s) {
  const Vec2 v(s.vx, s.vy);
  const double speed = v.norm();
  return speed < kStandingSpeed ? Vec2(1, 0) : Vec2(v / speed);
}

std::int64_t geometry_hash_of(const std::string& wkt) {
  Hasher h;
  h.add(wkt.data(), wkt.size());
  // SQLite integers are signed 64-bit: store the same bits.
  return std::bit_cast<std::int64_t>(h.value());
}

Aabb2 bounds_of(const WalkableArea& area) {
  Aabb2 box;
  for (const Polygon2& p : area.outer)
    for (const Vec2& v : p.vertices) box.add(v);
  return box;
}

}  // namespace

std::string walkable_area_wkt(const WalkableArea& area) {
  std::vector<std::size_t> regions;
  for (std::size_t i = 0; i < area.outer.size(); ++i)
    if (is_ring(area.outer[i])) regions.push_back(i);
  const auto holes_of = [&](std::size_t i) -> const std::vector<Polygon2>& {
    static const std::vector<Polygon2> none;
    return i < area.holes.size() ? area.holes[i] : none;
  };

  if (regions.empty()) return "POLYGON EMPTY";
  std::string wkt;
  if (regions.size() == 1) {
    wkt = "POLYGON ";
    append_polygon(wkt, area.outer[regions[0]], holes_of(regions[0]));
    return wkt;
  }
  wkt = "MULTIPOLYGON (";
  for (std::size_t k = 0; k < regions.size(); ++k) {
    if (k > 0) wkt += ", ";
    append_polygon(wkt, area.outer[regions[k]], holes_of(regions[k]));
  }
  wkt += ')';
  return wkt;
}

struct TrajectorySqliteWriter::Impl {
  std::filesystem::path path;
  Database db;
  Statement insert_sample;
  Statement insert_frame;
  Statement set_metadata;
  std::int64_t geometry_hash = 0;
  Aabb2 bounds;  // of the walkable area and of every position written
  bool finished = false;

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path, what + ": " + (db ? sqlite3_errmsg(db.get()) : "out of memory"));
  }
  void exec(std::string_view sql, const char* what) const {
    if (sqlite3_exec(db.get(), std::string(sql).c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) fail(what);
  }
  Statement prepare(std::string_view sql) const {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db.get(), sql.data(), static_cast<int>(sql.size()), &s, nullptr) != SQLITE_OK)
      fail("cannot prepare \"" + std::string(sql) + "\"");
    return Statement(s);
  }
  // Runs a bound statement to completion and makes it ready for the next row.
  void step(const Statement& s, const char* what) const {
    const int rc = sqlite3_step(s.get());
    sqlite3_reset(s.get());
    if (rc != SQLITE_DONE) fail(what);
  }

  void open();
  void put_metadata(std::string_view key, const std::string& value) const;
  void put_bounds() const;
  void insert_frame_rows(const TrajectoryFrame& frame);
};

void TrajectorySqliteWriter::Impl::open() {
  std::error_code ec;
  std::filesystem::remove(path, ec);  // "an existing file is replaced": tables would clash otherwise
  if (ec) throw InputError(path, "cannot replace the existing database: " + ec.message());
  sqlite3* handle = nullptr;
  const int rc = sqlite3_open_v2(path.string().c_str(), &handle, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  db.reset(handle);  // the handle is allocated (and must be closed) even when opening fails
  if (rc != SQLITE_OK) fail("cannot create the SQLite trajectory database");
  // The database is a by-product rebuilt by the next run: no need to survive
  // a power cut, and waiting for the disk at every commit would dominate.
  exec("PRAGMA synchronous = OFF; PRAGMA journal_mode = MEMORY;", "cannot configure the database");
}

void TrajectorySqliteWriter::Impl::put_metadata(std::string_view key, const std::string& value) const {
  sqlite3_bind_text(set_metadata.get(), 1, key.data(), static_cast<int>(key.size()), SQLITE_TRANSIENT);
  sqlite3_bind_text(set_metadata.get(), 2, value.data(), static_cast<int>(value.size()), SQLITE_TRANSIENT);
  step(set_metadata, "cannot write the metadata");
}

// The visualiser frames its view with these; it reports a recording without them as empty.
void TrajectorySqliteWriter::Impl::put_bounds() const {
  if (bounds.empty()) return;
  put_metadata("xmin", number_text(bounds.min.x()));
  put_metadata("xmax", number_text(bounds.max.x()));
  put_metadata("ymin", number_text(bounds.min.y()));
  put_metadata("ymax", number_text(bounds.max.y()));
}

void TrajectorySqliteWriter::Impl::insert_frame_rows(const TrajectoryFrame& frame) {
  sqlite3_stmt* s = insert_sample.get();
  const auto frame_number = static_cast<sqlite3_int64>(frame.frame);
  for (const TrajectorySample& agent : frame.agents) {
    const Vec2 ori = heading(agent);
    sqlite3_bind_int64(s, 1, frame_number);
    sqlite3_bind_int64(s, 2, agent.id);
    sqlite3_bind_double(s, 3, position_value(agent.x));
    sqlite3_bind_double(s, 4, position_value(agent.y));
    sqlite3_bind_double(s, 5, ori.x());
    sqlite3_bind_double(s, 6, ori.y());
    step(insert_sample, "cannot write a trajectory row");
    bounds.add(Vec2(agent.x, agent.y));
  }
  sqlite3_bind_int64(insert_frame.get(), 1, frame_number);
  sqlite3_bind_int64(insert_frame.get(), 2, geometry_hash);
  step(insert_frame, "cannot write the frame's geometry");
}

TrajectorySqliteWriter::TrajectorySqliteWriter(const std::filesystem::path& path, const TrajectoryHeader& header,
                                               const WalkableArea& area)
    : impl_(std::make_unique<Impl>()) {
  Impl& w = *impl_;
  w.path = path;
  w.open();
  w.exec("BEGIN", "cannot start a transaction");
  w.exec(kSchema, "cannot create the tables");
  w.set_metadata = w.prepare("INSERT OR REPLACE INTO metadata(key, value) VALUES(?, ?)");
  w.put_metadata("version", std::to_string(kJupedsimDatabaseVersion));
  // Frames are numbered step / every, so a frame lasts dt · every seconds.
  w.put_metadata("fps", number_text(1.0 / (header.dt * header.every)));
  w.put_metadata("every_nth_frame", std::to_string(header.every));
  w.bounds = header.bounds;
  w.bounds.add(bounds_of(area));
  w.put_bounds();

  const std::string wkt = walkable_area_wkt(area);
  w.geometry_hash = geometry_hash_of(wkt);
  const Statement insert_geometry = w.prepare("INSERT INTO geometry(hash, wkt) VALUES(?, ?)");
  sqlite3_bind_int64(insert_geometry.get(), 1, w.geometry_hash);
  sqlite3_bind_text(insert_geometry.get(), 2, wkt.data(), static_cast<int>(wkt.size()), SQLITE_TRANSIENT);
  w.step(insert_geometry, "cannot write the geometry");
  w.exec("COMMIT", "cannot create the tables");

  w.insert_sample = w.prepare(
      "INSERT INTO trajectory_data(frame, id, pos_x, pos_y, ori_x, ori_y) VALUES(?, ?, ?, ?, ?, ?)");
  w.insert_frame = w.prepare("INSERT INTO frame_data(frame, geometry_hash) VALUES(?, ?)");
}

// Statements are finalised before the database is closed (reverse member order).
TrajectorySqliteWriter::~TrajectorySqliteWriter() = default;

void TrajectorySqliteWriter::write(const TrajectoryFrame& frame) {
  Impl& w = *impl_;
  if (w.finished) throw std::logic_error("TrajectorySqliteWriter::write after finish()");
  w.exec("BEGIN", "cannot start a transaction");
  try {
    w.insert_frame_rows(frame);
    w.exec("COMMIT", "cannot commit a frame");
  } catch (...) {
    sqlite3_exec(w.db.get(), "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

void TrajectorySqliteWriter::finish() {
  Impl& w = *impl_;
  if (w.finished) return;
  w.put_bounds();  // now including every position written
  w.insert_sample.reset();
  w.insert_frame.reset();
  w.set_metadata.reset();
  if (sqlite3_close(w.db.get()) != SQLITE_OK) w.fail("cannot close the database");
  (void)w.db.release();  // closed above
  w.finished = true;
}

}  // namespace throng::output
