#include "cli/study_dir.hpp"

#include <CLI/CLI.hpp>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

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

constexpr const char* kLockFile = "/smctune.lock";

long ReadPid(int fd) {
  char buf[32] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return -1;
  char* end = nullptr;
  const long pid = std::strtol(buf, &end, 10);
  return pid > 0 ? pid : -1;
}

std::string LiveRun(const std::string& what, long pid, const std::string& dir) {
  return what + ": a running smctune (pid " + (pid > 0 ? std::to_string(pid) : "unknown") +
         ") is writing " + dir + "; wait for it to end or stop it";
}

}  // namespace

FolderLock::FolderLock(const std::string& dir, const std::string& what) {
  const std::string file = dir + kLockFile;
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(what + ": cannot create " + file + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    const long pid = ReadPid(fd_);
    ::close(fd_);
    fd_ = -1;
    if (e == EWOULDBLOCK) throw InputError(LiveRun(what, pid, dir));
    throw InputError(what + ": cannot lock " + file + ": " + std::strerror(e));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 ||
      ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw InputError(what + ": cannot write " + file + ": " + std::strerror(e));
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

long FolderLock::Holder(const std::string& dir) {
  const int fd = ::open((dir + kLockFile).c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return 0;
  long pid = 0;
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    pid = errno == EWOULDBLOCK ? ReadPid(fd) : 0;
    if (pid == 0) pid = -1;
  }
  ::close(fd);  // releases the lock if it was taken here
  return pid;
}

void FolderLock::Release(const std::string& dir) {
  if (fd_ < 0) return;
  ::unlink((dir + kLockFile).c_str());  // while held: nobody takes a lock on a file going away
  ::close(fd_);
  fd_ = -1;
}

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
  if (lock) lock->Release(final);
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
  // A live run's folder is refused whatever the flags: --force would delete its files under it.
  for (const std::string& live : {d.work, d.final})
    if (const long pid = FolderLock::Holder(live))
      throw InputError(LiveRun("--out " + d.final, pid, live));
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
  try {
    d.lock = std::make_shared<FolderLock>(d.work, "--out " + d.final);
  } catch (const InputError&) {
    fs::remove_all(d.work, ec);
    throw;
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
  d.lock = std::make_shared<FolderLock>(at, "--resume " + d.final);
  try {
    {
      const StudyStore probe(at + "/study.db");
      if (probe.GetMeta("inputs").value_or("") != inputs)
        throw InputError("--resume " + d.final +
                         ": the study's inputs changed since it began (a scenario or gain file it "
                         "reads was edited); start a new study instead");
    }
    // A killed run in DIR.partial beside a non-empty DIR was a --force run: it replaces DIR
    // when it ends, as it would have.
    d.replace = at == d.work && NonEmptyDir(d.final);
    if (at == d.final) {
      // A study that ended (or was stopped by a signal) continues in DIR.partial like any other.
      std::error_code ec;
      fs::rename(d.final, d.work, ec);
      if (ec) throw InputError("cannot rename " + d.final + " to " + d.work + ": " + ec.message());
    }
  } catch (...) {
    d.lock->Release(at);  // a refused resume leaves the folder as it was
    throw;
  }
  return d;
}

std::vector<std::string> RecordedCommand(const std::vector<std::string>& args) {
  static const char* const kFileOptions[] = {"--scenario", "--gains", "--ensemble"};
  auto absolute = [](const std::string& v) {
    std::error_code ec;
    if (v.empty() || fs::path(v).is_absolute() || !fs::is_regular_file(v, ec)) return v;
    const fs::path a = fs::absolute(v, ec);
    return ec ? v : a.lexically_normal().string();
  };
  std::vector<std::string> out;
  bool values = false;  // the tokens after a file option, up to the next option
  for (const std::string& t : args) {
    if (!t.empty() && t[0] == '-') {
      values = false;
      std::string recorded = t;
      for (const char* o : kFileOptions) {
        const std::string name = o;
        if (t == name) values = true;
        if (t.rfind(name + "=", 0) == 0)
          recorded = name + "=" + absolute(t.substr(name.size() + 1));
      }
      out.push_back(recorded);
    } else {
      out.push_back(values ? absolute(t) : t);
    }
  }
  return out;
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
  if (spec.substr(c1 + 1) == "final") return;  // TestFinalSignal
  const long n = std::atol(spec.c_str() + c1 + 1);
  store->SetInterruptHook(n, sig, spec.find(":flush") != std::string::npos);
}

int TestFinalSignal() {
  const char* env = std::getenv("SMCTUNE_TEST_INTERRUPT");
  if (!env) return 0;
  const std::string spec = env;
  return spec == "INT:final" ? SIGINT : spec == "TERM:final" ? SIGTERM : 0;
}

}  // namespace smctune
