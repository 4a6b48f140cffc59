// The trade-off's report as the server and the CLI write it: the table (CSV) and JSON.
#include "tradeoff.h"

#include <algorithm>
#include <cmath>

#include "io/csv.h"

namespace flexmbd::server {

namespace {

std::string num(double v) { return io::formatNumber(v); }

}  // namespace

std::string tradeoffCsv(const TradeoffReport& r) {
  std::string out;
  std::vector<std::string> bodies;
  for (const auto& row : r.rows)
    for (const auto& [b, f] : row.formulation)
      if (std::find(bodies.begin(), bodies.end(), b) == bodies.end()) bodies.push_back(b);
  for (const auto& b : bodies) out += "formulation." + b + ",";
  out += "integrator,step,rtol,status,cpu_s,coordinates,steps,rejected,newton_iterations,"
         "factorizations,error_rel,error_rms_rel,error_per_rtol";
  for (const auto& s : r.sensors) out += "," + s + ".max_abs," + s + ".rms_abs," + s + ".max_rel";
  out += ",energy_drift,energy_drift_rel,constraint_drift,within_tolerance,error\n";
  for (const auto& row : r.rows) {
    for (const auto& b : bodies) {
      std::string label;
      for (const auto& [bb, f] : row.formulation)
        if (bb == b) label = f;
      out += label + ",";
    }
    out += row.integrator + "," + num(row.step) + "," + (row.rtol ? num(*row.rtol) : "") + "," +
           row.status + "," + num(row.cpu_s) + "," + std::to_string(row.coordinates) + "," +
           std::to_string(row.stats.steps) + "," + std::to_string(row.stats.rejected) + "," +
           std::to_string(row.stats.newton_iterations) + "," +
           std::to_string(row.stats.factorizations) + "," + num(row.error_rel) + "," +
           num(row.error_rms_rel) + "," + (row.rtol ? num(row.error_rel / *row.rtol) : "");
    for (const auto& s : r.sensors) {
      const SensorError* e = nullptr;
      for (const auto& x : row.errors)
        if (x.sensor == s) e = &x;
      out += e ? "," + num(e->max_abs) + "," + num(e->rms_abs) + "," + num(e->max_rel) : ",,,";
    }
    std::string err = row.error;
    std::replace(err.begin(), err.end(), '"', '\'');
    out += "," + num(row.energy_drift) + "," + num(row.energy_drift_rel) + "," +
           num(row.constraint_drift) + "," + (row.within ? "1" : "0") + ",\"" + err + "\"\n";
  }
  return out;
}

nlohmann::ordered_json tradeoffJson(const TradeoffReport& r) {
  using ojson = nlohmann::ordered_json;
  auto number = [](double v) { return std::isfinite(v) ? ojson(v) : ojson(nullptr); };
  ojson rows = ojson::array();
  for (const auto& row : r.rows) {
    ojson f = ojson::object();
    for (const auto& [b, l] : row.formulation) f[b] = l;
    ojson errs = ojson::object();
    for (const auto& e : row.errors)
      errs[e.sensor] = {{"max_abs", number(e.max_abs)}, {"rms_abs", number(e.rms_abs)},
                        {"scale", number(e.scale)},     {"max_rel", number(e.max_rel)},
                        {"rms_rel", number(e.rms_rel)}};
    rows.push_back({{"formulation", f},
                    {"integrator", row.integrator},
                    {"step", row.step},
                    {"rtol", row.rtol ? ojson(*row.rtol) : ojson(nullptr)},
                    {"label", tradeoffRowLabel(row)},
                    {"status", row.status},
                    {"error", row.error},
                    {"cpu_s", row.cpu_s},
                    {"coordinates", row.coordinates},
                    {"steps", row.stats.steps},
                    {"rejected", row.stats.rejected},
                    {"newton_iterations", row.stats.newton_iterations},
                    {"factorizations", row.stats.factorizations},
                    {"error_rel", number(row.error_rel)},
                    {"error_rms_rel", number(row.error_rms_rel)},
                    // Tolerance proportionality: the error over rtol (adaptive rows).
                    {"error_per_rtol", row.rtol ? number(row.error_rel / *row.rtol) : ojson(nullptr)},
                    {"sensors", errs},
                    {"energy_drift", number(row.energy_drift)},
                    {"energy_drift_rel", number(row.energy_drift_rel)},
                    {"constraint_drift", number(row.constraint_drift)},
                    {"within_tolerance", row.within},
                    {"warnings", row.warnings}});
  }
  return {{"model", r.model},
          {"sensors", r.sensors},
          {"tolerance", r.tolerance},
          {"reference", {{"how", r.reference}, {"cpu_s", r.reference_cpu_s},
                         {"check", number(r.reference_check)}}},
          {"cheapest", r.cheapest >= 0 ? ojson(r.cheapest) : ojson(nullptr)},
          {"most_accurate", r.most_accurate >= 0 ? ojson(r.most_accurate) : ojson(nullptr)},
          {"verdict", r.verdict},
          {"warnings", r.warnings},
          {"cancelled", r.cancelled},
          {"rows", rows}};
}

}  // namespace flexmbd::server
