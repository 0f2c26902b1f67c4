#include "results/compare_history.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "core/math.hpp"
#include "results/csv.hpp"

namespace smctune {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The text of a regular file of at most kMaxHistoryBytes.
std::string ReadHistoryText(const std::string& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::is_regular_file(st))
    throw InputError("cannot read " + path + ": not a regular file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError("cannot read " + path + ": " + ec.message());
  if (static_cast<long long>(size) > kMaxHistoryBytes)
    throw InputError("cannot read " + path + ": " + std::to_string(size) + " bytes exceeds the " +
                     std::to_string(kMaxHistoryBytes) + "-byte limit of a history file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

long ParseLong(const std::string& s, const std::string& where) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno != 0 || v < 0)
    throw InputError(where + ": \"" + s + "\" is not a nonnegative integer");
  return v;
}

double ParseCost(const std::string& s, const std::string& where) {
  if (s.empty()) return kNaN;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (*end != '\0' || !std::isfinite(v))
    throw InputError(where + ": \"" + s + "\" is not a finite number");
  return v;
}

bool ParseFlag(const std::string& s, const std::string& where) {
  if (s == "0") return false;
  if (s == "1") return true;
  throw InputError(where + ": \"" + s + "\" is not 0 or 1");
}

}  // namespace

std::string HistoryBeside(const std::string& gains_path) {
  const std::filesystem::path p(gains_path);
  const std::filesystem::path h = p.parent_path() / "history.csv";
  std::error_code ec;
  return std::filesystem::is_regular_file(h, ec) ? h.string() : std::string();
}

TuneHistory ReadTuneHistory(const std::string& path, const std::vector<std::string>& extra) {
  TuneHistory h;
  h.file = path;
  h.extra_columns = extra;
  CsvReader in(ReadHistoryText(path), path);
  std::vector<std::string> head, cells;
  if (!in.Next(&head)) throw InputError(path + ": empty file, no header");
  auto col = [&](const std::string& name) {
    const auto it = std::find(head.begin(), head.end(), name);
    if (it == head.end()) throw InputError(path + " line 1: no column \"" + name + "\"");
    return static_cast<std::size_t>(it - head.begin());
  };
  const std::size_t c_start = col("start"), c_stage = col("stage"), c_index = col("index"),
                    c_cost = col("cost"), c_feas = col("feasible"), c_out = col("outcome"),
                    c_art = col("artefact");
  std::vector<std::size_t> c_extra;
  for (const std::string& name : extra) c_extra.push_back(col(name));
  while (in.Next(&cells)) {
    const std::string where = path + " line " + std::to_string(in.line());
    if (cells.size() != head.size())
      throw InputError(where + ": " + std::to_string(cells.size()) + " columns, the header has " +
                       std::to_string(head.size()));
    HistoryEvaluation e;
    e.start =
        static_cast<int>(std::min<long>(ParseLong(cells[c_start], where + " start"), 1 << 20));
    e.stage =
        static_cast<int>(std::min<long>(ParseLong(cells[c_stage], where + " stage"), 1 << 20));
    e.index = ParseLong(cells[c_index], where + " index");
    e.cost = ParseCost(cells[c_cost], where + " cost");
    e.feasible = ParseFlag(cells[c_feas], where + " feasible");
    e.ok = cells[c_out] == "ok";
    e.artefact = ParseFlag(cells[c_art], where + " artefact");
    for (std::size_t k = 0; k < c_extra.size(); ++k)
      e.extra.push_back(ParseCost(cells[c_extra[k]], where + " " + extra[k]));
    h.rows.push_back(e);
  }
  return h;
}

std::vector<double> BestSoFar(const TuneHistory& h) {
  std::vector<double> best(h.rows.size(), kNaN);
  std::map<int, double> by_start;
  for (std::size_t i = 0; i < h.rows.size(); ++i) {
    const HistoryEvaluation& e = h.rows[i];
    auto it = by_start.find(e.start);
    if (e.Counts() && (it == by_start.end() || e.cost < it->second))
      it = by_start.insert_or_assign(e.start, e.cost).first;
    if (it != by_start.end()) best[i] = it->second;
  }
  return best;
}

namespace {

Json NumOrNull(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json AnnotationNumber(const std::optional<Json>& t, const char* a, const char* b) {
  if (!t || !t->is_object() || !t->contains(a) || !(*t)[a].is_object() || !(*t)[a].contains(b))
    return nullptr;
  const Json& x = (*t)[a][b];
  return x.is_number() ? x : Json(nullptr);
}

Json StageAlgorithm(const std::optional<Json>& t, int stage) {
  if (!t || !t->is_object() || !t->contains("provenance")) return nullptr;
  const Json& p = (*t)["provenance"];
  if (!p.is_object() || !p.contains("stages") || !p["stages"].is_array()) return nullptr;
  const Json& s = p["stages"];
  if (stage < 0 || static_cast<std::size_t>(stage) >= s.size() || !s[stage].is_object() ||
      !s[stage].contains("algorithm") || !s[stage]["algorithm"].is_string())
    return nullptr;
  return s[stage]["algorithm"];
}

}  // namespace

Json HistoryJson(const std::string& set_id, const TuneHistory& h, const std::optional<Json>& tuning,
                 const std::string& data_file, const std::string& figure) {
  const std::vector<double> best = BestSoFar(h);
  Json j;
  j["set"] = set_id;
  j["file"] = h.file;
  j["evaluations"] = h.rows.size();
  long counted = 0;
  double overall = kNaN;
  int best_start = -1;
  long best_index = -1;
  Json starts = Json::array();
  for (std::size_t i = 0; i < h.rows.size();) {
    const int s = h.rows[i].start;
    Json js{{"start", s}};
    Json stages = Json::array();
    std::size_t n = 0;
    while (i < h.rows.size() && h.rows[i].start == s) {
      const int g = h.rows[i].stage;
      const long first = h.rows[i].index;
      long last = first;
      while (i < h.rows.size() && h.rows[i].start == s && h.rows[i].stage == g) {
        const HistoryEvaluation& e = h.rows[i];
        last = e.index;
        if (e.Counts()) {
          ++counted;
          if (!(e.cost >= overall)) {
            overall = e.cost;
            best_start = e.start;
            best_index = e.index;
          }
        }
        ++i;
        ++n;
      }
      stages.push_back({{"stage", g},
                        {"algorithm", StageAlgorithm(tuning, g)},
                        {"first_index", first},
                        {"last_index", last},
                        {"best_cost", NumOrNull(best[i - 1])}});
    }
    js["evaluations"] = n;
    js["best_cost"] = NumOrNull(best[i - 1]);
    js["stages"] = stages;
    starts.push_back(js);
  }
  j["counted"] = counted;
  j["best_cost"] = NumOrNull(overall);
  j["best_start"] = best_start < 0 ? Json(nullptr) : Json(best_start);
  j["best_index"] = best_index < 0 ? Json(nullptr) : Json(best_index);
  j["annotation_cost"] = AnnotationNumber(tuning, "cost", "tuned");
  j["paper_cost"] = AnnotationNumber(tuning, "cost", "paper");
  j["starts"] = starts;
  j["data_file"] = data_file;
  j["figure"] = figure;
  return j;
}

std::string ConvergenceDataText(const TuneHistory& h) {
  const std::vector<double> best = BestSoFar(h);
  std::vector<std::vector<double>> cols(5);
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < h.rows.size(); ++i) {
    const HistoryEvaluation& e = h.rows[i];
    cols[0].push_back(e.start);
    cols[1].push_back(e.stage);
    cols[2].push_back(static_cast<double>(e.index + 1));
    cols[3].push_back(e.Counts() ? e.cost : kNaN);
    cols[4].push_back(best[i]);
    rows.push_back(i);
  }
  return PlotTableText({"start[-]", "stage[-]", "evaluation[-]", "feasible_cost[-]", "best[-]"},
                       cols, rows);
}

AxisFit ConvergenceAxis(const TuneHistory& h, double paper_cost) {
  std::vector<double> v;
  for (const HistoryEvaluation& e : h.rows)
    if (e.Counts()) v.push_back(e.cost);
  if (std::isfinite(paper_cost)) v.push_back(paper_cost);
  return FitAxis(v);
}

PlotFigure ConvergenceFigure(const std::string& name, const std::string& title,
                             const std::string& data_file, const Json& hj, double paper_cost,
                             const AxisFit& y) {
  PlotFigure f;
  f.name = name;
  f.title = title;
  PlotPanel p;
  p.xlabel = "evaluation (within its start)";
  p.ylabel = "cost (the paper's gains: sum of the weights)";
  p.y_axis = y;
  std::size_t k = 0;
  for (const Json& s : hj["starts"]) {
    const int start = s["start"].get<int>();
    const std::string color = PlotColor(static_cast<std::size_t>(start));
    const std::string st = std::to_string(start);
    p.curves.push_back(PlotCurve{data_file, "3", "(($1==" + st + ") ? $4 : 1/0)",
                                 "start " + st + ": feasible evaluations", color, 1.0, 1,
                                 "points pt 7 ps 0.25"});
    for (const Json& g : s["stages"]) {
      const int stage = g["stage"].get<int>();
      const std::string alg = g["algorithm"].is_string() ? g["algorithm"].get<std::string>() : "";
      p.curves.push_back(PlotCurve{
          data_file, "3", "(($1==" + st + " && $2==" + std::to_string(stage) + ") ? $5 : 1/0)",
          "start " + st + ", stage " + std::to_string(stage) + (alg.empty() ? "" : " " + alg) +
              ": best feasible",
          color, PlotWidth(k % 2 == 0 ? 0 : 1), PlotDash(static_cast<std::size_t>(stage)),
          "steps"});
      ++k;
    }
  }
  if (std::isfinite(paper_cost) && paper_cost > 0.0)
    p.curves.push_back(PlotCurve{"", "", FormatNumber("%.17g", paper_cost), "the paper's gains",
                                 "#000000", 1.2, 2, "lines"});
  f.panels.push_back(p);
  return f;
}

}  // namespace smctune
