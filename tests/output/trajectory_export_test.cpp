// Trajectories for other tools: the CSV rows byte for byte, and a SQLite
// database with the tables, columns, metadata and geometry that JuPedSim's
// visualiser and PedPy read.
#include "throng/output/trajectory_export.hpp"

#include "throng/core/error.hpp"
#include "throng/core/hash.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace throng::output {
namespace {

namespace fs = std::filesystem;

class TrajectoryExport : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("throng-export-" + std::to_string(::getpid()) + "-" + info->test_suite_name() + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path path(const std::string& name) const { return dir_ / name; }

 private:
  fs::path dir_;
};

std::string text_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Polygon2 box(double x0, double y0, double x1, double y1) { return {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}}; }
Polygon2 reversed(Polygon2 p) {
  std::reverse(p.vertices.begin(), p.vertices.end());
  return p;
}

// A 10 m square with a 2 m hole in the middle.
WalkableArea square_with_hole() {
  WalkableArea area;
  area.outer = {box(0, 0, 10, 10)};
  area.holes = {{reversed(box(4, 4, 6, 6))}};
  return area;
}

TrajectoryFrame small_frame() {
  TrajectoryFrame f;
  f.frame = 3;
  f.step = 6;
  f.time_s = 0.3;
  f.agents = {{1, 1.5f, -2.25f, 0.0f, 0.1f, -0.00001f}, {7, 612.125f, 80.5f, 3.0f, -1.25f, 0.0f}};
  return f;
}

// ---- CSV ---------------------------------------------------------------------

TEST_F(TrajectoryExport, CsvRowsAreExact) {
  TrajectoryCsvWriter csv(path("t.csv"));
  csv.write(small_frame());
  TrajectoryFrame later = small_frame();
  later.frame = 4, later.time_s = 0.4, later.agents.resize(1);
  csv.write(later);
  csv.finish();
  EXPECT_EQ(text_of(path("t.csv")),
            "frame,time,id,x,y,z,vx,vy\n"
            "3,0.3000,1,1.5000,-2.2500,0.0000,0.1000,0.0000\n"
            "3,0.3000,7,612.1250,80.5000,3.0000,-1.2500,0.0000\n"
            "4,0.4000,1,1.5000,-2.2500,0.0000,0.1000,0.0000\n");
}

TEST_F(TrajectoryExport, CsvOfAnEmptyRunIsTheHeader) {
  TrajectoryCsvWriter csv(path("t.csv"));
  csv.write(TrajectoryFrame{});
  csv.finish();
  EXPECT_EQ(text_of(path("t.csv")), "frame,time,id,x,y,z,vx,vy\n");
}

TEST_F(TrajectoryExport, CsvLargerThanTheBufferKeepsEveryRow) {
  TrajectoryFrame f;
  for (std::uint32_t id = 0; id < 30000; ++id) f.agents.push_back({id, 1, 2, 3, 4, 5});
  {
    TrajectoryCsvWriter csv(path("t.csv"));
    csv.write(f);
    csv.finish();
  }
  const std::string text = text_of(path("t.csv"));
  EXPECT_GT(text.size(), std::size_t{1} << 20);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 30001);
  EXPECT_TRUE(text.ends_with("0,0.0000,29999,1.0000,2.0000,3.0000,4.0000,5.0000\n"));
}

TEST_F(TrajectoryExport, CsvUnwritablePathIsAnInputError) {
  std::ofstream(path("plain-file")) << "x";
  EXPECT_THROW(TrajectoryCsvWriter(path("plain-file") / "t.csv"), InputError);
}

// ---- WKT ---------------------------------------------------------------------

TEST_F(TrajectoryExport, WktOfASquareWithAHole) {
  EXPECT_EQ(walkable_area_wkt(square_with_hole()),
            "POLYGON ((0.0000 0.0000, 10.0000 0.0000, 10.0000 10.0000, 0.0000 10.0000, 0.0000 0.0000), "
            "(4.0000 6.0000, 6.0000 6.0000, 6.0000 4.0000, 4.0000 4.0000, 4.0000 6.0000))");
}

TEST_F(TrajectoryExport, WktOrientsShellsCounterClockwiseAndHolesClockwise) {
  WalkableArea flipped;
  flipped.outer = {reversed(box(0, 0, 10, 10))};
  flipped.holes = {{box(4, 4, 6, 6)}};
  EXPECT_EQ(walkable_area_wkt(flipped), walkable_area_wkt(square_with_hole()));
}

TEST_F(TrajectoryExport, WktOfTwoRegionsIsAMultiPolygon) {
  WalkableArea area;
  area.outer = {box(0, 0, 1, 1), box(612.3456, -80.5, 700, -70)};
  area.holes = {{}, {}};
  EXPECT_EQ(walkable_area_wkt(area),
            "MULTIPOLYGON (((0.0000 0.0000, 1.0000 0.0000, 1.0000 1.0000, 0.0000 1.0000, 0.0000 0.0000)), "
            "((612.3456 -80.5000, 700.0000 -80.5000, 700.0000 -70.0000, 612.3456 -70.0000, 612.3456 -80.5000)))");
}

TEST_F(TrajectoryExport, WktWithoutRegionsIsEmpty) { EXPECT_EQ(walkable_area_wkt({}), "POLYGON EMPTY"); }

// ---- SQLite --------------------------------------------------------------------

// Every row of a query, each column as text ("NULL" for null).
using Rows = std::vector<std::vector<std::string>>;

class Database {
 public:
  explicit Database(const fs::path& path) {
    if (sqlite3_open_v2(path.string().c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK)
      ADD_FAILURE() << "cannot open " << path << ": " << sqlite3_errmsg(db_);
  }
  ~Database() { sqlite3_close(db_); }
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  Rows query(const std::string& sql) const {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) {
      ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db_);
      return {};
    }
    Rows rows;
    while (sqlite3_step(s) == SQLITE_ROW) {
      std::vector<std::string>& row = rows.emplace_back();
      for (int c = 0; c < sqlite3_column_count(s); ++c) {
        const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(s, c));
        row.emplace_back(text ? text : "NULL");
      }
    }
    sqlite3_finalize(s);
    return rows;
  }
  std::string value(const std::string& sql) const {
    const Rows rows = query(sql);
    return rows.size() == 1 && rows[0].size() == 1 ? rows[0][0] : "<" + std::to_string(rows.size()) + " rows>";
  }
  double number(const std::string& sql) const { return std::stod(value(sql)); }

 private:
  sqlite3* db_ = nullptr;
};

TrajectoryHeader sqlite_header() {
  TrajectoryHeader h;
  h.scene = "square";
  h.dt = 0.05;
  h.every = 2;
  h.bounds.add(Vec2(0, 0));
  h.bounds.add(Vec2(10, 10));
  return h;
}

// Three frames: two agents, then four (one of them walking at (3, 4) m/s), then none.
void write_database(const fs::path& path) {
  TrajectorySqliteWriter writer(path, sqlite_header(), square_with_hole());
  TrajectoryFrame f;
  f.frame = 0;
  f.agents = {{1, 1.5f, 2.5f, 0, 0, 0}, {2, 8, 9, 0, 0.5f, 0}};
  writer.write(f);
  f.frame = 1;
  f.agents = {{1, 1.75f, 2.5f, 0, 3, 4}, {2, 8, 9.25f, 0, 0, -0.0001f}, {3, 12.5f, -1, 0, 0, 0}, {4, 0.3f, 5, 0, 0, 0}};
  writer.write(f);
  f.frame = 2;
  f.agents.clear();
  writer.write(f);
  writer.finish();
}

TEST_F(TrajectoryExport, SqliteHasJuPedSimsTablesAndIndices) {
  write_database(path("t.sqlite"));
  const Database db(path("t.sqlite"));
  EXPECT_EQ(db.query("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name"),
            (Rows{{"frame_data"}, {"geometry"}, {"metadata"}, {"trajectory_data"}}));
  EXPECT_EQ(db.query("SELECT name, tbl_name FROM sqlite_master WHERE type = 'index' AND sql IS NOT NULL ORDER BY name"),
            (Rows{{"frame_id_idx", "trajectory_data"}, {"geometry_hash", "geometry"}}));
  // PRAGMA table_info: name, type, not null.
  EXPECT_EQ(db.query("SELECT name, type, \"notnull\" FROM pragma_table_info('trajectory_data')"),
            (Rows{{"frame", "INTEGER", "1"},
                  {"id", "INTEGER", "1"},
                  {"pos_x", "REAL", "1"},
                  {"pos_y", "REAL", "1"},
                  {"ori_x", "REAL", "1"},
                  {"ori_y", "REAL", "1"}}));
  EXPECT_EQ(db.query("SELECT name, type FROM pragma_table_info('metadata')"),
            (Rows{{"key", "TEXT"}, {"value", "TEXT"}}));
  EXPECT_EQ(db.query("SELECT name, type FROM pragma_table_info('geometry')"),
            (Rows{{"hash", "INTEGER"}, {"wkt", "TEXT"}}));
  EXPECT_EQ(db.query("SELECT name, type FROM pragma_table_info('frame_data')"),
            (Rows{{"frame", "INTEGER"}, {"geometry_hash", "INTEGER"}}));
}

TEST_F(TrajectoryExport, SqliteMetadataHasVersionFpsAndBounds) {
  write_database(path("t.sqlite"));
  const Database db(path("t.sqlite"));
  EXPECT_EQ(db.value("SELECT value FROM metadata WHERE key = 'version'"), "3");
  EXPECT_DOUBLE_EQ(db.number("SELECT value FROM metadata WHERE key = 'fps'"), 10.0);  // 1 / (0.05 s · 2)
  EXPECT_EQ(db.value("SELECT value FROM metadata WHERE key = 'every_nth_frame'"), "2");
  // The walkable area's bounds, widened by the agent that stood outside it.
  EXPECT_EQ(db.number("SELECT value FROM metadata WHERE key = 'xmin'"), 0.0);
  EXPECT_EQ(db.number("SELECT value FROM metadata WHERE key = 'xmax'"), 12.5);
  EXPECT_EQ(db.number("SELECT value FROM metadata WHERE key = 'ymin'"), -1.0);
  EXPECT_EQ(db.number("SELECT value FROM metadata WHERE key = 'ymax'"), 10.0);
}

TEST_F(TrajectoryExport, SqliteHoldsEveryRowAndFrame) {
  write_database(path("t.sqlite"));
  const Database db(path("t.sqlite"));
  EXPECT_EQ(db.value("SELECT count(*) FROM trajectory_data"), "6");
  EXPECT_EQ(db.value("SELECT count(*) FROM frame_data"), "3");
  EXPECT_EQ(db.value("SELECT count(*) FROM geometry"), "1");
  EXPECT_EQ(db.query("SELECT frame, id, pos_x, pos_y FROM trajectory_data WHERE frame = 1 ORDER BY id"),
            (Rows{{"1", "1", "1.75", "2.5"}, {"1", "2", "8.0", "9.25"}, {"1", "3", "12.5", "-1.0"}, {"1", "4", "0.3", "5.0"}}));
  // Rounded to 0.1 mm: 0.3, not the float's binary expansion 0.30000001192092896.
  EXPECT_EQ(db.value("SELECT pos_x FROM trajectory_data WHERE frame = 1 AND id = 4"), "0.3");
  // What PedPy's load_trajectory_from_jupedsim_sqlite selects.
  EXPECT_EQ(db.query("select frame, id, pos_x as x, pos_y as y from trajectory_data").size(), 6u);
}

TEST_F(TrajectoryExport, SqliteOrientationIsTheWalkingDirection) {
  write_database(path("t.sqlite"));
  const Database db(path("t.sqlite"));
  EXPECT_DOUBLE_EQ(db.number("SELECT ori_x FROM trajectory_data WHERE frame = 1 AND id = 1"), 0.6);
  EXPECT_DOUBLE_EQ(db.number("SELECT ori_y FROM trajectory_data WHERE frame = 1 AND id = 1"), 0.8);
  EXPECT_DOUBLE_EQ(db.number("SELECT ori_x FROM trajectory_data WHERE frame = 0 AND id = 2"), 1.0);
  // Standing, or all but standing: the default heading.
  EXPECT_EQ(db.query("SELECT ori_x, ori_y FROM trajectory_data WHERE frame = 1 AND id = 2"), (Rows{{"1.0", "0.0"}}));
  EXPECT_EQ(db.query("SELECT ori_x, ori_y FROM trajectory_data WHERE frame = 0 AND id = 1"), (Rows{{"1.0", "0.0"}}));
}

TEST_F(TrajectoryExport, SqliteGeometryIsTheWktAndItsHash) {
  write_database(path("t.sqlite"));
  const Database db(path("t.sqlite"));
  const std::string wkt = walkable_area_wkt(square_with_hole());
  EXPECT_EQ(db.value("SELECT wkt FROM geometry"), wkt);
  Hasher h;
  h.add(wkt.data(), wkt.size());
  EXPECT_EQ(std::stoll(db.value("SELECT hash FROM geometry")), std::bit_cast<std::int64_t>(h.value()));
  EXPECT_EQ(db.query("SELECT frame FROM frame_data WHERE geometry_hash = (SELECT hash FROM geometry) ORDER BY frame"),
            (Rows{{"0"}, {"1"}, {"2"}}));
}

TEST_F(TrajectoryExport, SqliteReplacesAnExistingFile) {
  std::ofstream(path("t.sqlite")) << "not a database";
  write_database(path("t.sqlite"));
  const Database db(path("t.sqlite"));
  EXPECT_EQ(db.value("SELECT count(*) FROM trajectory_data"), "6");
}

TEST_F(TrajectoryExport, SqliteFramesWrittenBeforeAnUnfinishedEndAreKept) {
  {
    TrajectorySqliteWriter writer(path("t.sqlite"), sqlite_header(), square_with_hole());
    writer.write(small_frame());
  }  // destroyed without finish(): each frame was its own transaction
  const Database db(path("t.sqlite"));
  EXPECT_EQ(db.value("SELECT count(*) FROM trajectory_data WHERE frame = 3"), "2");
}

TEST_F(TrajectoryExport, SqliteUnwritablePathIsAnInputError) {
  std::ofstream(path("plain-file")) << "x";
  EXPECT_THROW(TrajectorySqliteWriter(path("plain-file") / "t.sqlite", sqlite_header(), square_with_hole()),
               InputError);
  EXPECT_THROW(TrajectorySqliteWriter(path("no-such-dir") / "t.sqlite", sqlite_header(), square_with_hole()),
               InputError);
}

}  // namespace
}  // namespace throng::output
