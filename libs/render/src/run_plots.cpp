#include "throng/render/run_plots.hpp"

#include "throng/core/error.hpp"
#include "throng/render/chart.hpp"
#include "throng/runtime/peak_density.hpp"
#include "throng/output/trajectory_file.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <optional>
#include <string_view>

namespace throng::render {
namespace {

namespace fs = std::filesystem;

constexpr double kCellM = 0.5;                  // [m] side of a density cell
constexpr double kCountRadiusM = runtime::PeakDensityGrid::kCountRadiusM;
constexpr double kHighDensity = runtime::PeakDensityGrid::kHighDensity;
constexpr std::uint64_t kMaxDensityFrames = 2000;  // more frames than this are sampled every k-th
constexpr std::size_t kMaxCells = 16'000'000;   // the cell side doubles until the grid fits
constexpr double kFlowWindowS = 5.0;            // [s] centred moving average of the exit flow

const ChartFrame kFrame{1280, 720, 1.3, {255, 255, 255, 255}};

std::string fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

// ---- inputs ----------------------------------------------------------------

// A numeric CSV file with a header row, as run_output.cpp writes them.
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  std::size_t column(std::string_view name, const fs::path& path) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end()) throw InputError(path, "no column '" + std::string(name) + "'", 1);
    return static_cast<std::size_t>(it - columns.begin());
  }
};

std::vector<std::string> split_fields(std::string_view line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.emplace_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

CsvTable read_csv(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the file");
  CsvTable table;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1) {
      table.columns = split_fields(line);
      if (table.columns.empty() || table.columns.front() != "time_s")
        throw InputError(path, "the header must start with time_s", 1);
      continue;
    }
    if (line.empty()) continue;
    const std::vector<std::string> fields = split_fields(line);
    if (fields.size() != table.columns.size())
      throw InputError(path, "the row has " + std::to_string(fields.size()) + " fields, the header " +
                                 std::to_string(table.columns.size()), line_no);
    std::vector<double> row;
    for (const std::string& f : fields) {
      double v = 0;
      const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
      if (ec != std::errc() || end != f.data() + f.size() || !std::isfinite(v))
        throw InputError(path, "not a number: '" + f + "'", line_no);
      row.push_back(v);
    }
    if (!table.rows.empty() && row[0] < table.rows.back()[0]) throw InputError(path, "time goes backwards", line_no);
    table.rows.push_back(std::move(row));
  }
  if (line_no == 0) throw InputError(path, "the file is empty");
  return table;
}

// What the plots take from summary.json; every field optional.
struct RunSummary {
  std::string scene;
  std::optional<double> evacuation_time_s;
};

RunSummary read_summary(const fs::path& path) {
  RunSummary s;
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the file");
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (!j.is_object()) throw InputError(path, "not a JSON object");
    if (const auto it = j.find("scene"); it != j.end() && it->is_string()) s.scene = it->get<std::string>();
    if (const auto it = j.find("evacuation_time_s"); it != j.end() && it->is_number())
      s.evacuation_time_s = it->get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, std::string("malformed JSON: ") + e.what());
  }
  return s;
}

std::string titled(std::string_view what, const std::string& scene) {
  return scene.empty() ? std::string(what) : std::string(what) + ": " + scene;
}

// ---- density map -------------------------------------------------------------

// Local density by counting: at every sampled frame, the agents within
// kCountRadiusM of a cell's centre divided by that disc's area (π m²); a
// cell keeps its peak over the frames. The disc is not clipped to the
// walkable area, so next to a wall the figure errs low, never high. Cells no
// agent ever came near have no data.
Aabb2 agent_bounds(const output::TrajectoryReader& reader, std::uint64_t stride) {
  Aabb2 box;
  for (std::uint64_t f = 0; f < reader.frame_count(); f += stride)
    for (const output::TrajectorySample& s : reader.frame(f).agents) box.add(Vec2(s.x, s.y));
  return box;
}

// The peak density grid over the walkable area, from every (or every k-th) frame.
void read_peak_density(const output::TrajectoryReader& reader, output::RunSeries& series) {
  const std::uint64_t frames = reader.frame_count();
  series.density_frames = frames;
  series.density_stride = std::max<std::uint64_t>(1, (frames + kMaxDensityFrames - 1) / kMaxDensityFrames);
  Aabb2 box = reader.header().bounds;
  if (box.empty()) box = agent_bounds(reader, series.density_stride);
  series.density = runtime::PeakDensityGrid(box, kCellM, kMaxCells);
  for (std::uint64_t f = 0; f < frames; f += series.density_stride) {
    for (const output::TrajectorySample& s : reader.frame(f).agents) series.density.count(s.x, s.y);
    series.density.end_frame();
  }
  if (series.scene.empty()) series.scene = reader.header().scene;
}

std::string ordinal(std::uint64_t n) {
  const std::uint64_t tens = n % 100, ones = n % 10;
  const char* suffix = tens >= 11 && tens <= 13 ? "th" : ones == 1 ? "st" : ones == 2 ? "nd" : ones == 3 ? "rd" : "th";
  return std::to_string(n) + suffix;
}

void write_density_map(const output::RunSeries& series, const fs::path& out, std::span<const Segment2> walls,
                       RunPlotFiles& files) {
  const runtime::PeakDensityGrid& g = series.density;
  HeatMap map;
  map.world = g.box();
  map.columns = g.columns(), map.rows = g.rows();
  map.values.resize(g.peak_counts().size());
  for (std::size_t i = 0; i < g.peak_counts().size(); ++i)
    map.values[i] = g.peak_counts()[i] > 0 ? runtime::PeakDensityGrid::density_of(g.peak_counts()[i]) : std::nan("");
  const double above = g.area_above_m2(kHighDensity), peak = g.peak_per_m2();
  files.area_above_4_m2 = above;
  files.peak_density_per_m2 = peak;

  map.title = titled("Peak density", series.scene);
  map.subtitle = "area above 4 /m²: " + fixed(above, 1) + " m²   ·   peak " + fixed(peak, 1) + " /m²   ·   agents within " +
                 fixed(kCountRadiusM, 0) + " m of each " + fixed(g.cell_m(), 1) + " m cell / π m²";
  if (series.density_stride > 1)
    map.subtitle += "   ·   every " + ordinal(series.density_stride) + " of " + std::to_string(series.density_frames) +
                    " frames";
  map.colour_bar_title = "peak density [1/m²]";
  map.min = 0;
  map.max = std::max(kHighDensity + 1, std::ceil(peak));
  map.max_map_px = 1000;
  for (const Segment2& w : walls) map.outlines.push_back({{w.a, w.b}, false, {40, 40, 40, 220}, 1.2});
  map.frame_scale = kFrame.scale;
  write_png(draw_heat_map(map), out);
  files.written.push_back(out);
}

// ---- evacuation curve --------------------------------------------------------

void write_evacuation_curve(const output::RunSeries& series, const fs::path& out, RunPlotFiles& files) {
  enum { kTime, kSpawned, kExited, kStuck, kRemaining };
  XyChart chart;
  chart.frame = kFrame;
  chart.title = titled("Evacuation", series.scene);
  chart.x.title = "time [s]";
  chart.y.title = "agents";
  chart.x.min = 0, chart.y.min = 0;
  chart.legend_corner = Corner::top_left;  // above the remaining curve's start, clear of the "all out" line
  Series rem{"remaining in the building", {}, SeriesStyle::line, chart_palette(0), 2.5, false};
  Series out_series{"exited", {}, SeriesStyle::line, chart_palette(2), 2.5, false};
  Series stuck_series{"stuck", {}, SeriesStyle::line, chart_palette(5), 2.0, false};
  double stuck_max = 0;
  for (const auto& row : series.over_time) {
    rem.points.emplace_back(row[kTime], row[kRemaining]);
    out_series.points.emplace_back(row[kTime], row[kExited]);
    stuck_series.points.emplace_back(row[kTime], row[kStuck]);
    stuck_max = std::max(stuck_max, row[kStuck]);
  }
  chart.series = {rem, out_series};
  if (stuck_max > 0) chart.series.push_back(stuck_series);
  if (!series.over_time.empty()) {
    const auto& last = series.over_time.back();
    chart.subtitle = fixed(last[kSpawned], 0) + " spawned, " + fixed(last[kExited], 0) + " exited, " +
                     fixed(last[kRemaining], 0) + " remaining after " + fixed(last[kTime], 1) + " s";
  }
  if (series.evacuation_time_s)
    chart.lines.push_back({Orientation::vertical, *series.evacuation_time_s,
                           "all out at " + fixed(*series.evacuation_time_s, 1) + " s", {90, 90, 90, 255}});
  write_png(draw_xy_chart(chart), out);
  files.written.push_back(out);
}

// ---- exit flow ----------------------------------------------------------------

// Row i of the exit flow is the mean flow over (t[i-1], t[i]]. The smoothed
// flow at t is the persons counted in [t - w/2, t + w/2] (each interval
// contributing in proportion to its overlap) over the part of that window
// the run covers.
std::vector<Vec2> smoothed_flow(const std::vector<std::vector<double>>& rows, std::size_t column) {
  std::vector<Vec2> points;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double t = rows[i][0];
    const double lo = std::max(rows.front()[0], t - kFlowWindowS / 2), hi = std::min(rows.back()[0], t + kFlowWindowS / 2);
    double persons = 0;
    for (std::size_t j = 1; j < rows.size(); ++j) {
      const double overlap = std::min(hi, rows[j][0]) - std::max(lo, rows[j - 1][0]);
      if (overlap > 0) persons += rows[j][column] * overlap;
    }
    points.emplace_back(t, hi > lo ? persons / (hi - lo) : rows[i][column]);
  }
  return points;
}

void write_exit_flow(const output::RunSeries& series, const fs::path& out, RunPlotFiles& files) {
  XyChart chart;
  chart.frame = kFrame;
  chart.title = titled("Flow through each exit", series.scene);
  chart.subtitle = "centred moving average over " + fixed(kFlowWindowS, 0) + " s";
  chart.x.title = "time [s]";
  chart.y.title = "flow [persons/s]";
  chart.x.min = 0, chart.y.min = 0;
  for (std::size_t c = 0; c < series.exit_names.size(); ++c)
    chart.series.push_back(
        {series.exit_names[c], smoothed_flow(series.exit_flow, c + 1), SeriesStyle::line, std::nullopt, 2.0, false});
  if (chart.series.empty()) chart.subtitle = "the scene has no exits";
  write_png(draw_xy_chart(chart), out);
  files.written.push_back(out);
}

void make_output_directory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError(dir, "cannot create the output directory" + (ec ? ": " + ec.message() : std::string()));
}

void read_over_time(const fs::path& csv, output::RunSeries& series) {
  const CsvTable table = read_csv(csv);
  const std::array<std::size_t, 5> columns{0, table.column("spawned", csv), table.column("exited", csv),
                                           table.column("stuck", csv), table.column("remaining", csv)};
  for (const std::vector<double>& row : table.rows) {
    std::array<double, 5> values{};
    for (std::size_t k = 0; k < columns.size(); ++k) values[k] = row[columns[k]];
    series.over_time.push_back(values);
  }
}

void read_exit_flow(const fs::path& csv, output::RunSeries& series) {
  CsvTable table = read_csv(csv);
  series.exit_names.assign(table.columns.begin() + 1, table.columns.end());
  series.exit_flow = std::move(table.rows);
}

}  // namespace

RunPlotFiles write_run_plots(const output::RunSeries& series, const fs::path& out_dir, std::span<const Segment2> walls) {
  make_output_directory(out_dir);
  RunPlotFiles files;
  if (series.density_frames > 0) write_density_map(series, out_dir / "density_map.png", walls, files);
  if (!series.over_time.empty()) write_evacuation_curve(series, out_dir / "evacuation_curve.png", files);
  if (!series.exit_flow.empty() || !series.exit_names.empty()) write_exit_flow(series, out_dir / "exit_flow.png", files);
  return files;
}

RunPlotFiles write_run_plots(const fs::path& run_dir, const fs::path& out_dir, std::span<const Segment2> walls) {
  const fs::path trajectories = run_dir / "trajectories.bin", over_time = run_dir / "agents_over_time.csv",
                 exit_flow = run_dir / "exit_flow.csv", summary_file = run_dir / "summary.json";
  const auto present = [](const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec);
  };
  if (!present(trajectories) && !present(over_time) && !present(exit_flow))
    throw InputError(run_dir, "nothing to plot: no trajectories.bin, agents_over_time.csv or exit_flow.csv");
  output::RunSeries series;
  if (present(summary_file)) {
    const RunSummary summary = read_summary(summary_file);
    series.scene = summary.scene;
    series.evacuation_time_s = summary.evacuation_time_s;
  }
  if (present(over_time)) read_over_time(over_time, series);
  if (present(exit_flow)) read_exit_flow(exit_flow, series);
  if (present(trajectories)) read_peak_density(output::TrajectoryReader(trajectories), series);
  make_output_directory(out_dir);
  RunPlotFiles files;
  if (present(trajectories)) write_density_map(series, out_dir / "density_map.png", walls, files);
  if (present(over_time)) write_evacuation_curve(series, out_dir / "evacuation_curve.png", files);
  if (present(exit_flow)) write_exit_flow(series, out_dir / "exit_flow.png", files);
  return files;
}

}  // namespace throng::render
