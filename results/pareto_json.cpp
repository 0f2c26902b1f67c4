// front.json, front.csv and the picked gain set of a Pareto front (results/pareto.hpp).
#include <cstdio>

#include "core/math.hpp"
#include "results/csv.hpp"
#include "results/pareto.hpp"
#include "results/run_io.hpp"

namespace smctune {

std::string RawColumnName(const std::string& group, const std::string& metric, bool several) {
  return several ? group + "." + metric : metric;
}

namespace {

Json Named(const std::vector<std::string>& names, const std::vector<double>& values) {
  Json j = Json::object();
  for (std::size_t i = 0; i < names.size() && i < values.size(); ++i) j[names[i]] = values[i];
  return j;
}

std::vector<std::string> FreePaths(const ParetoFront& f) {
  std::vector<std::string> out;
  for (const ParetoFreeParameter& p : f.free) out.push_back(p.path);
  return out;
}

Json PointJson(const ParetoFront& f, std::size_t i) {
  const ParetoPoint& p = f.points[i];
  Json j;
  j["index"] = i;
  j["evaluation"] = p.evaluation;
  j["dominates_paper"] = p.dominates_paper;
  j["ratio"] = Named(f.objectives, p.ratio);
  j["raw"] = Named(f.raw_columns, p.raw);
  Json cons = Json::array();
  for (const ParetoConstraintValue& c : p.constraints)
    cons.push_back({{"name", c.name},
                    {"value", c.value},
                    {"limit", c.limit},
                    {"margin", c.margin},
                    {"g", c.g}});
  j["constraints"] = cons;
  j["free"] = Named(FreePaths(f), p.free_values);
  j["gains"] = GainSetToJson(p.gains);
  return j;
}

Json RunJson(const ParetoRunInfo& r) {
  Json j;
  j["algorithm"] = r.algorithm;
  j["budget"] = r.budget;
  j["seed"] = r.seed;
  j["threads"] = r.threads;
  j["population"] = r.population;
  j["generations"] = r.generations;
  j["evaluations"] = r.evaluations;
  j["feasible"] = r.feasible;
  j["infeasible"] = r.infeasible;
  j["failures"] = Json::object();
  for (const auto& [label, n] : r.failures) j["failures"][label] = n;
  j["seconds"] = r.seconds;
  return j;
}

}  // namespace

Json ParetoFrontJson(const ParetoFront& f) {
  Json j;
  j["objectives"] = f.objectives;
  j["raw_columns"] = f.raw_columns;
  j["groups"] = f.groups;
  std::vector<double> ones(f.objectives.size(), 1.0);
  std::vector<double> paper_free;
  for (const ParetoFreeParameter& p : f.free) paper_free.push_back(p.paper);
  j["paper"] = {{"ratio", Named(f.objectives, ones)},
                {"raw", Named(f.raw_columns, f.paper_raw)},
                {"free", Named(FreePaths(f), paper_free)}};
  j["hypervolume"] = {{"value", f.hypervolume},
                      {"reference", std::vector<double>(f.objectives.size(), f.hv_reference)},
                      {"paper", f.paper_hypervolume},
                      {"points_inside", f.hv_points}};
  j["knee"] = {{"index", f.knee ? Json(*f.knee) : Json(nullptr)},
               {"method", f.knee_method},
               {"distance", f.knee ? Json(f.knee_distance) : Json(nullptr)},
               {"region", f.knee_region}};
  j["dominating_paper"] = f.dominating;
  Json fp = Json::array();
  for (const ParetoFreeParameter& p : f.free)
    fp.push_back({{"name", p.name},
                  {"path", p.path},
                  {"lo", p.lo},
                  {"hi", p.hi},
                  {"scale", p.scale},
                  {"paper", p.paper}});
  j["free_parameters"] = fp;
  j["constraints"] = f.constraints;
  j["run"] = RunJson(f.run);
  j["scenarios"] = Json::array();
  for (const Scenario& s : f.scenarios) j["scenarios"].push_back(ScenarioToJson(s));
  j["simulation"] = SimOptionsToJson(f.sim);
  j["provenance"] = ProvenanceJson();
  j["points"] = Json::array();
  for (std::size_t i = 0; i < f.points.size(); ++i) j["points"].push_back(PointJson(f, i));
  return j;
}

std::string ParetoFrontCsv(const ParetoFront& f) {
  std::vector<std::string> head = {"index"};
  head.insert(head.end(), f.raw_columns.begin(), f.raw_columns.end());
  for (const std::string& p : FreePaths(f)) head.push_back(p);
  std::string out;
  AppendCsvRecord(&out, head);
  char buf[40];
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    out += std::to_string(i);
    for (double v : f.points[i].raw) {
      std::snprintf(buf, sizeof buf, ",%.17g", v);
      out += buf;
    }
    for (double v : f.points[i].free_values) {
      std::snprintf(buf, sizeof buf, ",%.17g", v);
      out += buf;
    }
    out += "\n";
  }
  return out;
}

Json PickedGainSetJson(const Json& front, std::size_t index, const std::string& from) {
  const Json& p = front.at("points").at(index);
  Json g = p.at("gains");
  Json a;
  a["from"] = from;
  a["index"] = index;
  a["knee"] = front.at("knee").at("index") == Json(index);
  a["objectives"] = front.at("objectives");
  a["ratio"] = p.at("ratio");
  a["raw"] = p.at("raw");
  a["dominates_paper"] = p.at("dominates_paper");
  a["constraints"] = p.at("constraints");
  a["scenarios"] = front.at("scenarios");
  a["simulation"] = front.at("simulation");
  g[kGainSetAnnotationKey]["pareto"] = a;
  return g;
}

}  // namespace smctune
