#include "cli/study_dir.hpp"

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "core/math.hpp"
#include "tuner/study_store.hpp"
#include "tuner/tuning_problem.hpp"

namespace smctune {
namespace {

namespace fs = std::filesystem;

std::string Trim(std::string dir) {
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  return dir;
}

bool NonEmptyDir(const std::string& dir) {
  std::error_code ec;
  return fs::is_directory(dir, ec) && !fs::is_empty(dir, ec);
}

/// The folder that holds the study store of `dir`, or "" if none does.
std::string FindStudy(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir + ".partial/study.db", ec)) return dir + ".partial";
  if (fs::exists(dir + "/study.db", ec)) return dir;
  return "";
}

}  // namespace

void StudyDir::Commit() const {
  std::error_code ec;
  std::string old;
  if (replace && fs::exists(final, ec)) {
    old = final + ".replaced." + std::to_string(::getpid());
    fs::rename(final, old, ec);
    if (ec) throw InputError("cannot replace " + final + ": " + ec.message());
  }
  fs::rename(work, final, ec);  // onto a missing or empty folder
  if (ec) throw InputError("cannot rename " + work + " to " + final + ": " + ec.message());
  if (!old.empty()) fs::remove_all(old, ec);
}

StudyDir CreateOutputDir(const std::string& out, bool force, const std::string& hint) {
  StudyDir d;
  d.final = Trim(out);
  d.work = d.final + ".partial";
  d.replace = force;
  std::error_code ec;
  if (d.final.empty()) throw InputError("--out is empty");
  const std::string leaf = fs::path(d.final).filename().string();
  if (leaf == "." || leaf == ".." || d.final == "/")
    throw InputError("--out " + d.final + " must name a folder of its own (not ., .. or /)");
  if (fs::exists(d.final, ec) && !fs::is_directory(d.final, ec))
    throw InputError("--out " + d.final + " exists and is not a folder");
  if (!force && NonEmptyDir(d.final))
    throw InputError("--out " + d.final + " is not empty: pass --force to replace it" + hint);
  if (fs::exists(d.work, ec) || fs::is_symlink(d.work, ec)) {
    if (!force)
      throw InputError("an interrupted run is in " + d.work + ": pass --force to discard it" +
                       hint);
    fs::remove_all(d.work, ec);
    if (ec) throw InputError("cannot remove " + d.work + ": " + ec.message());
  }
  try {
    EnsureOutputDir(d.work);
  } catch (const InputError& e) {
    std::error_code ignored;
    fs::remove(d.work, ignored);  // EnsureOutputDir may have created it before failing
    throw InputError("--out " + d.final + ": " + e.what());
  }
  return d;
}

StudyDir CreateStudyDir(const std::string& out, bool force) {
  return CreateOutputDir(out, force,
                         ", or --resume " + Trim(out) + " to continue the study it holds");
}

OutputRun::~OutputRun() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(dir_.work, ec);
}

void OutputRun::Commit() {
  dir_.Commit();
  committed_ = true;
}

StudyDir ResumeStudyDir(const std::string& dir, const std::string& inputs) {
  StudyDir d;
  d.final = Trim(dir);
  d.work = d.final + ".partial";
  const std::string at = FindStudy(d.final);
  if (at.empty())
    throw InputError("--resume " + d.final + ": no study there (no study.db in " + d.final +
                     " or " + d.work + ")");
  {
    const StudyStore probe(at + "/study.db");
    if (probe.GetMeta("inputs").value_or("") != inputs)
      throw InputError("--resume " + d.final +
                       ": the study's inputs changed since it began (a scenario or gain file it "
                       "reads was edited); start a new study instead");
  }
  if (at == d.final) {
    // A study that ended (or was stopped by a signal) continues in DIR.partial like any other.
    std::error_code ec;
    fs::rename(d.final, d.work, ec);
    if (ec) throw InputError("cannot rename " + d.final + " to " + d.work + ": " + ec.message());
  }
  return d;
}

TuneArgs ResumedTuneArgs(const std::string& dir) {
  const std::string at = FindStudy(Trim(dir));
  if (at.empty())
    throw InputError("--resume " + dir + ": no study there (no study.db in " + dir + " or " +
                     Trim(dir) + ".partial)");
  std::vector<std::string> command;
  {
    // Whether a write-ahead log is there is looked at before opening makes one.
    std::error_code ec;
    const std::string wal = at + "/study.db-wal";
    const bool had_wal = fs::exists(wal, ec);
    const StudyStore store(at + "/study.db");
    const auto text = store.GetMeta("command");
    if (!text) {
      // The command is the study's first write and is checkpointed into study.db at once:
      // without it, what the write-ahead log held was lost, or the run was killed as it began.
      std::string why = "its write-ahead log " + wal;
      why += had_wal ? " is damaged, or the run was killed as it began"
                     : " is missing (lost with what it held)";
      throw InputError("--resume " + dir + ": the study records no command: " + why +
                       "; start a new study");
    }
    command = Json::parse(*text).get<std::vector<std::string>>();
  }
  TuneArgs a;
  CLI::App app{"tune"};
  AddTuneOptions(&app, a);
  std::vector<std::string> reversed(command.rbegin(), command.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    throw InputError("--resume " + dir + ": the recorded command does not parse: " + e.what());
  }
  a.command = command;
  a.out_dir = Trim(dir);
  a.force = false;
  return a;
}

Json StudyInputs(const SimulationTuningProblem& problem, const TuneArgs& a) {
  const TuningSetup& s = problem.setup();
  Json j;
  j["base"] = GainSetToJson(s.space.base());
  j["scenarios"] = Json::array();
  for (const Scenario& sc : s.scenarios) j["scenarios"].push_back(ScenarioToJson(sc));
  j["free"] = Json::array();
  for (const FreeParameter& f : s.space.parameters())
    j["free"].push_back({{"name", f.name},
                         {"lo", f.lo},
                         {"hi", f.hi},
                         {"scale", f.scale == Scale::kLog ? "log" : "linear"}});
  j["objective"] = s.cost.ObjectiveString();
  j["constraints"] = Json::array();
  for (const auto& c : s.cost.constraints) j["constraints"].push_back(c.ToString());
  j["algorithm"] = a.algorithm;
  j["budget"] = a.budget;
  j["seed"] = a.seed;
  j["starts"] = a.starts;
  j["max_seconds"] = a.max_seconds;
  return j;
}

void InstallTestInterruptHook(StudyStore* store) {
  if (const char* full = std::getenv("SMCTUNE_TEST_STORE_FULL"); full && *full)
    store->SetFullHook(std::atol(full));
  const char* env = std::getenv("SMCTUNE_TEST_INTERRUPT");
  if (!env || !*env) return;
  const std::string spec = env;
  const auto c1 = spec.find(':');
  const std::string name = spec.substr(0, c1);
  const int sig = name == "INT" ? SIGINT : name == "TERM" ? SIGTERM : name == "KILL" ? SIGKILL : 0;
  if (sig == 0 || c1 == std::string::npos)
    throw InputError("SMCTUNE_TEST_INTERRUPT = \"" + spec + "\" must read INT|TERM|KILL:N[:flush]");
  const long n = std::atol(spec.c_str() + c1 + 1);
  store->SetInterruptHook(n, sig, spec.find(":flush") != std::string::npos);
}

}  // namespace smctune
