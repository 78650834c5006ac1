// The trace plots (trace_plots.h). Chi-square band: Bar-Shalom, Li and Kirubarajan 2001,
// 5.4.2 (the NEES of a consistent filter is chi-square with n dof).
#include "mcb/report/trace_plots.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "mcb/core/csv_table.h"
#include "mcb/stats/chi_square.h"
#include "report/plot_json.h"

namespace mcb::report {
namespace {

Json JsonNumber(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

struct Columns {
  std::map<std::string, std::vector<double>> c;
  std::size_t rows = 0;
  const std::vector<double>& operator[](const std::string& name) const { return c.at(name); }
  bool Has(const std::string& name) const { return c.count(name) > 0; }
};

Expected<Columns> Read(std::string_view csv) {
  auto table = CsvTable::Parse(csv, "trace");
  if (!table.ok()) return table.error();
  Columns out;
  out.rows = table->rows();
  for (const std::string& h : table->header()) {
    auto col = table->Column(h, /*allow_empty=*/true);
    if (!col.ok()) return col.error();
    out.c[h] = std::move(*col);
  }
  for (const char* need : {"time_s", "est_x_m", "sigma_x_m", "truth_x_m", "nees", "nees_dof"})
    if (!out.Has(need)) return InputError{"trace", std::string("no column '") + need + "'", "bad_trace"};
  return out;
}

Json TimeAxis() { return {{"field", "t"}, {"type", "quantitative"}, {"title", "time (s)"}}; }

Plot ErrorPlot(const Columns& c, const TraceContext& ctx) {
  const bool planar = ctx.robot == "planar" && c.Has("sigma_y_m");
  Json rows = Json::array();
  std::size_t bound_rows = 0;
  for (std::size_t i = 0; i < c.rows; ++i) {
    double e, band;
    if (planar) {
      e = c["position_error_m"][i];
      band = 2.0 * std::hypot(c["sigma_x_m"][i], c["sigma_y_m"][i]);
    } else {
      e = c["est_x_m"][i] - c["truth_x_m"][i];
      band = 2.0 * c["sigma_x_m"][i];
    }
    if (!std::isfinite(e) || !std::isfinite(band)) continue;
    Json row = {{"t", c["time_s"][i]}, {"e", e}, {"lo", planar ? 0.0 : -band}, {"hi", band}};
    // The posterior Cramer-Rao bound (simulated worlds): the RMS position error no estimator
    // can beat at this step; the rail's signed error gets it on both sides.
    const double b = c.Has("bound_position_sigma_m") ? c["bound_position_sigma_m"][i] : NAN;
    if (std::isfinite(b)) {
      row["bound"] = b;
      if (!planar) row["bound_lo"] = -b;
      ++bound_rows;
    }
    rows.push_back(std::move(row));
  }
  const std::string title = std::string(planar ? "Position error and the filter's 2-sigma radius"
                                               : "Position error and the filter's +-2 sigma band") +
                            (bound_rows > 0 ? ", dashed: the Cramer-Rao bound" : "");
  Json spec = SpecSkeleton("error", "error", title, ctx.title, rows.size());
  spec["data"] = {{"values", rows}};
  const std::string axis = planar ? "position error |p_est - p_true| (m)" : "position error est - truth (m)";
  Json band = {{"mark", {{"type", "area"}, {"opacity", 0.25}, {"color", "#4c78a8"}}},
               {"encoding", {{"x", TimeAxis()},
                             {"y", {{"field", "lo"}, {"type", "quantitative"}, {"title", axis}}},
                             {"y2", {{"field", "hi"}}}}}};
  Json line = {{"name", "primary"},
               {"mark", {{"type", "line"}, {"color", "#e45756"}, {"strokeWidth", 1}}},
               {"encoding", {{"x", TimeAxis()},
                             {"y", {{"field", "e"}, {"type", "quantitative"}, {"title", axis}}}}}};
  spec["layer"] = {band, line};
  if (bound_rows > 0) {
    const Json dashed = {{"type", "line"}, {"color", "#222222"}, {"strokeWidth", 1}, {"strokeDash", {4, 3}}};
    for (const char* field : {"bound", "bound_lo"}) {
      if (planar && std::string(field) == "bound_lo") continue;
      spec["layer"].push_back({{"name", field},
                               {"mark", dashed},
                               {"encoding", {{"x", TimeAxis()},
                                             {"y", {{"field", field}, {"type", "quantitative"}, {"title", axis}}}}}});
    }
    spec["usermeta"]["mcbench"]["series"] = {{"bound", bound_rows}};
  }
  return MakePlot("error", "error", title, rows.size(), spec, "");
}

Plot NeesPlot(const Columns& c, const TraceContext& ctx) {
  Json rows = Json::array();
  std::map<int, std::pair<double, double>> bounds;
  for (std::size_t i = 0; i < c.rows; ++i) {
    const double nees = c["nees"][i];
    const int dof = static_cast<int>(c["nees_dof"][i]);
    if (!std::isfinite(nees) || dof <= 0) continue;
    auto it = bounds.find(dof);
    if (it == bounds.end())
      it = bounds.emplace(dof, std::make_pair(ChiSquareQuantile(0.025, dof), ChiSquareQuantile(0.975, dof))).first;
    rows.push_back({{"t", c["time_s"][i]}, {"nees", nees}, {"lo", it->second.first},
                    {"hi", it->second.second}, {"dof", dof}});
  }
  const std::string title = "NEES and the 95% chi-square band";
  Json spec = SpecSkeleton("nees", "nees", title, ctx.title, rows.size());
  spec["data"] = {{"values", rows}};
  const std::string axis = "NEES (chi-square, dof = state size)";
  Json band = {{"mark", {{"type", "area"}, {"opacity", 0.25}, {"color", "#54a24b"}}},
               {"encoding", {{"x", TimeAxis()},
                             {"y", {{"field", "lo"}, {"type", "quantitative"}, {"title", axis}}},
                             {"y2", {{"field", "hi"}}}}}};
  Json line = {{"name", "primary"},
               {"mark", {{"type", "line"}, {"color", "#4c78a8"}, {"strokeWidth", 1}, {"clip", true}}},
               {"encoding", {{"x", TimeAxis()},
                             {"y", {{"field", "nees"}, {"type", "quantitative"}, {"title", axis}}}}}};
  spec["layer"] = {band, line};
  return MakePlot("nees", "nees", title, rows.size(), spec, "");
}

Plot PathPlot(const Columns& c, const TraceContext& ctx) {
  Json reference = Json::array(), estimate = Json::array();
  double x_lo = INFINITY, x_hi = -INFINITY, y_lo = INFINITY, y_hi = -INFINITY;
  auto grow = [&](double x, double y) {
    x_lo = std::min(x_lo, x); x_hi = std::max(x_hi, x);
    y_lo = std::min(y_lo, y); y_hi = std::max(y_hi, y);
  };
  for (std::size_t i = 0; i < c.rows; ++i) {
    const double tx = c["truth_x_m"][i], ty = c["truth_y_m"][i];
    const double ex = c["est_x_m"][i], ey = c["est_y_m"][i];
    if (std::isfinite(tx) && std::isfinite(ty)) {
      reference.push_back({{"step", i}, {"x", tx}, {"y", ty}, {"series", "reference"}});
      grow(tx, ty);
    }
    if (std::isfinite(ex) && std::isfinite(ey)) {
      estimate.push_back({{"step", i}, {"x", ex}, {"y", ey}, {"series", "estimate"}});
      grow(ex, ey);
    }
  }
  // The odometry alone: drawn but not part of the extent (a drifting or jumping odometry would
  // shrink the map to a corner); clipped at the plot's edge.
  Json odometry = Json::array();
  if (c.Has("odom_x_m") && c.Has("odom_y_m"))
    for (std::size_t i = 0; i < c.rows; ++i) {
      const double ox = c["odom_x_m"][i], oy = c["odom_y_m"][i];
      if (std::isfinite(ox) && std::isfinite(oy))
        odometry.push_back({{"step", i}, {"x", ox}, {"y", oy}, {"series", "odometry"}});
    }
  Json beacons = Json::array();
  for (const BeaconMark& b : ctx.beacons) {
    beacons.push_back({{"id", b.id}, {"x", b.x_m}, {"y", b.y_m}, {"series", "beacon"}});
    grow(b.x_m, b.y_m);
  }
  if (!std::isfinite(x_lo)) x_lo = x_hi = y_lo = y_hi = 0;
  // Equal metres per pixel on both axes: the wider extent sets the scale.
  const double margin = 1.0;
  const double span = std::max(x_hi - x_lo, y_hi - y_lo) + 2 * margin;
  const double cx = 0.5 * (x_lo + x_hi), cy = 0.5 * (y_lo + y_hi);
  const Json x_domain = {cx - span / 2, cx + span / 2}, y_domain = {cy - span / 2, cy + span / 2};
  const std::string title = "Path over the lab map";
  Json spec = SpecSkeleton("path", "path", title, ctx.title, estimate.size());
  spec["usermeta"]["mcbench"]["series"] = {{"reference", reference.size()}, {"odometry", odometry.size()},
                                           {"beacons", beacons.size()}};
  spec["width"] = 520;
  spec["height"] = 520;
  const Json x = {{"field", "x"}, {"type", "quantitative"}, {"title", "x (m, map frame)"},
                  {"scale", {{"domain", x_domain}, {"nice", false}}}};
  const Json y = {{"field", "y"}, {"type", "quantitative"}, {"title", "y (m, map frame)"},
                  {"scale", {{"domain", y_domain}, {"nice", false}}}};
  const Json color = {{"field", "series"}, {"type", "nominal"}, {"title", ""},
                      {"scale", {{"domain", {"reference", "estimate", "odometry", "beacon"}},
                                 {"range", {"#54a24b", "#e45756", "#f58518", "#4c78a8"}}}}};
  Json layers = Json::array();
  if (ctx.map) {
    const MapImage& m = *ctx.map;
    layers.push_back({{"data", {{"values", {{{"url", m.url}, {"x", m.x_min_m}, {"x2", m.x_max_m},
                                             {"y", m.y_max_m}, {"y2", m.y_min_m}}}}}},
                      {"mark", {{"type", "image"}, {"aspect", false}, {"clip", true}, {"opacity", 0.6}}},
                      {"encoding", {{"x", x}, {"x2", {{"field", "x2"}}}, {"y", y}, {"y2", {{"field", "y2"}}},
                                    {"url", {{"field", "url"}, {"type", "nominal"}}}}}});
  }
  const Json by_step = {{"field", "step"}, {"type", "quantitative"}};
  if (!odometry.empty())
    layers.push_back({{"name", "odometry"},
                      {"data", {{"values", odometry}}},
                      {"mark", {{"type", "line"}, {"strokeWidth", 1.5}, {"strokeDash", {4, 3}}, {"clip", true}}},
                      {"encoding", {{"x", x}, {"y", y}, {"order", by_step}, {"color", color}}}});
  layers.push_back({{"name", "reference"},
                    {"data", {{"values", reference}}},
                    {"mark", {{"type", "line"}, {"strokeWidth", 1.5}, {"clip", true}}},
                    {"encoding", {{"x", x}, {"y", y}, {"order", {{"field", "step"}, {"type", "quantitative"}}},
                                  {"color", color}}}});
  layers.push_back({{"name", "primary"},
                    {"data", {{"values", estimate}}},
                    {"mark", {{"type", "line"}, {"strokeWidth", 1.5}, {"clip", true}}},
                    {"encoding", {{"x", x}, {"y", y}, {"order", {{"field", "step"}, {"type", "quantitative"}}},
                                  {"color", color}}}});
  if (!beacons.empty())
    layers.push_back({{"name", "beacons"},
                      {"data", {{"values", beacons}}},
                      {"mark", {{"type", "point"}, {"shape", "square"}, {"filled", true}, {"size", 60}}},
                      {"encoding", {{"x", x}, {"y", y}, {"color", color},
                                    {"tooltip", Json::array({{{"field", "id"}, {"title", "beacon"}}})}}}});
  spec["layer"] = std::move(layers);
  return MakePlot("path", "path", title, estimate.size(), spec, "");
}

Plot BuiltMapPlot(const TrialMap& m, const TraceContext& ctx) {
  const int k = std::max(1, (std::max(m.width, m.height) + 159) / 160);
  Json cells = Json::array();
  for (int r0 = 0; r0 < m.height; r0 += k) {
    for (int c0 = 0; c0 < m.width; c0 += k) {
      double top = 0.0;  // the block's most likely occupied observed cell: thin walls survive pooling
      bool observed = false;
      for (int r = r0; r < std::min(r0 + k, m.height); ++r)
        for (int c = c0; c < std::min(c0 + k, m.width); ++c) {
          const double p = m.probability[static_cast<std::size_t>(r) * static_cast<std::size_t>(m.width) +
                                         static_cast<std::size_t>(c)];
          if (p == 0.5) continue;  // unobserved
          top = observed ? std::max(top, p) : p;
          observed = true;
        }
      if (!observed) continue;
      const double x = m.origin_x_m + c0 * m.resolution_m, y = m.origin_y_m + r0 * m.resolution_m;
      cells.push_back({{"x", x}, {"x2", x + k * m.resolution_m}, {"y", y}, {"y2", y + k * m.resolution_m},
                       {"p", top}});
    }
  }
  const std::string title = "Built map (occupancy probability)";
  Json spec = SpecSkeleton("map", "map", title, ctx.title, cells.size());
  spec["usermeta"]["mcbench"]["block_cells"] = k;
  spec["width"] = 520;
  spec["height"] = static_cast<int>(std::lround(520.0 * m.height / std::max(1, m.width)));
  const double x_max = m.origin_x_m + m.width * m.resolution_m, y_max = m.origin_y_m + m.height * m.resolution_m;
  const Json x = {{"field", "x"}, {"type", "quantitative"}, {"title", "x (m, the map's frame)"},
                  {"scale", {{"domain", {m.origin_x_m, x_max}}, {"nice", false}}}};
  const Json y = {{"field", "y"}, {"type", "quantitative"}, {"title", "y (m, the map's frame)"},
                  {"scale", {{"domain", {m.origin_y_m, y_max}}, {"nice", false}}}};
  spec["layer"] = Json::array(
      {{{"name", "primary"},
        {"data", {{"values", cells}}},
        {"mark", {{"type", "rect"}}},
        {"encoding", {{"x", x}, {"x2", {{"field", "x2"}}}, {"y", y}, {"y2", {{"field", "y2"}}},
                      {"color", {{"field", "p"}, {"type", "quantitative"}, {"title", "p(occupied)"},
                                 {"scale", {{"domain", {0, 1}}, {"scheme", "greys"}}}}},
                      {"tooltip", Json::array({{{"field", "p"}, {"title", "p(occupied)"}, {"format", ".3f"}}})}}}}});
  return MakePlot("map", "map", title, cells.size(), spec, "");
}

}  // namespace

Expected<std::vector<Plot>> TracePlots(std::string_view trace_csv, const TraceContext& context) {
  auto columns = Read(trace_csv);
  if (!columns.ok()) return columns.error();
  std::vector<Plot> plots;
  // A trial without a covariance (grid-mapping's pose sources truth and odometry) has no band
  // and no NEES: those plots would be empty, so they are left out.
  for (Plot p : {ErrorPlot(*columns, context), NeesPlot(*columns, context)})
    if (p.marks > 0) plots.push_back(std::move(p));
  if (context.robot == "planar" && columns->Has("est_y_m") && columns->Has("truth_y_m"))
    plots.push_back(PathPlot(*columns, context));
  if (context.built_map && !context.built_map->empty()) plots.push_back(BuiltMapPlot(*context.built_map, context));
  return plots;
}

Expected<std::string> TraceCsvToJson(std::string_view trace_csv) {
  auto table = CsvTable::Parse(trace_csv, "trace");
  if (!table.ok()) return table.error();
  std::vector<std::vector<double>> cols;
  for (const std::string& h : table->header()) {
    auto col = table->Column(h, /*allow_empty=*/true);
    if (!col.ok()) return col.error();
    cols.push_back(std::move(*col));
  }
  Json rows = Json::array();
  for (std::size_t i = 0; i < table->rows(); ++i) {
    Json row = Json::array();
    for (const auto& col : cols) row.push_back(JsonNumber(col[i]));
    rows.push_back(std::move(row));
  }
  return Json{{"columns", table->header()}, {"rows", rows}}.dump();
}

}  // namespace mcb::report
