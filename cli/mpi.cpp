#include "cli/mpi.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <stdexcept>

#include "core/math.hpp"

#if SMCTUNE_HAVE_MPI
#include <mpi.h>
#endif

namespace smctune {

namespace {

int g_rank = 0, g_size = 1;  // MPI_COMM_WORLD, set once by MpiSession before any command runs
#if SMCTUNE_HAVE_MPI
bool g_initialised = false;
#endif

// Launched by an MPI launcher: OpenMPI's mpirun, PMIx (srun --mpi=pmix), PMI (MPICH, srun).
bool LaunchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

#if SMCTUNE_HAVE_MPI
// Per item: a status byte (0 result, 1 exception message), a 64-bit length, the bytes.
void PackItem(std::string* out, char status, const std::string& bytes) {
  out->push_back(status);
  const std::uint64_t len = bytes.size();
  out->append(reinterpret_cast<const char*>(&len), sizeof len);
  out->append(bytes);
}
#endif

}  // namespace

bool MpiCompiledIn() { return SMCTUNE_HAVE_MPI != 0; }
int MpiRank() { return g_rank; }
int MpiSize() { return g_size; }

MpiBatchEvaluator::MpiBatchEvaluator(std::shared_ptr<const BatchEvaluator> local)
    : local_(std::move(local)) {
  if (!local_) throw std::invalid_argument("MpiBatchEvaluator needs a local evaluator");
}

std::string MpiBatchEvaluator::name() const {
  return "mpi:" + std::to_string(MpiSize()) + "x" + local_->name();
}

std::size_t MpiBatchEvaluator::ShareBegin(std::size_t n, int rank) const {
  // Shares are whole lane groups (the last one may be shorter), so lanes stay filled.
  const std::size_t L = static_cast<std::size_t>(std::max(1, local_->lanes()));
  const std::size_t units = (n + L - 1) / L, R = static_cast<std::size_t>(MpiSize());
  return std::min(n, units * static_cast<std::size_t>(rank) / R * L);
}

std::vector<std::string> MpiBatchEvaluator::RunShare(std::size_t n, const std::string& payload,
                                                     const SerialRangeFn& range,
                                                     std::vector<char>* threw_out) const {
  const std::size_t begin = ShareBegin(n, MpiRank()), end = ShareBegin(n, MpiRank() + 1);
  std::vector<std::string> share(end - begin);
  std::vector<char> threw(end - begin, 0);
  local_->Run(end - begin, [&](std::size_t b, std::size_t e) {
    std::string error;
    try {
      std::vector<std::string> got = range(payload, begin + b, begin + e);
      if (got.size() == e - b) {
        std::move(got.begin(), got.end(), share.begin() + static_cast<std::ptrdiff_t>(b));
        return;
      }
      error = "a serialised range returned " + std::to_string(got.size()) + " results for " +
              std::to_string(e - b) + " items";
    } catch (const std::exception& ex) {
      error = ex.what();
    } catch (...) {
      error = "work item threw";
    }
    for (std::size_t i = b; i < e; ++i) {  // every item of a range that threw carries it
      share[i] = error;
      threw[i] = 1;
    }
  });
  *threw_out = std::move(threw);
  return share;
}

void SetUpOnEveryRank(const std::string& what, const std::function<void()>& setup) {
  std::exception_ptr error;
  try {
    setup();
  } catch (...) {
    error = std::current_exception();
  }
  if (MpiAllOk(!error)) return;
  if (error) std::rethrow_exception(error);
  throw InputError("another MPI rank could not set up " + what +
                   " (run it without mpirun to see why)");
}

std::shared_ptr<const BatchEvaluator> MakeCommandEvaluator(int threads, int lanes) {
  std::shared_ptr<const BatchEvaluator> local = MakeBatchEvaluator(threads, lanes);
  if (MpiSize() <= 1) return local;
  return std::make_shared<MpiBatchEvaluator>(std::move(local));
}

#if SMCTUNE_HAVE_MPI

namespace {

enum : std::int64_t { kStop = 0, kRun = 1 };

void Check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI error in ") + what);
}

}  // namespace

MpiSession::MpiSession(int* argc, char*** argv) {
  if (!LaunchedByMpi()) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided);
  g_initialised = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  if (provided < MPI_THREAD_SERIALIZED && g_size > 1) {
    // Batches may come from several threads of rank 0 (one at a time); without this level the
    // library does not allow it.
    error_ = "the MPI library does not provide MPI_THREAD_SERIALIZED";
  }
}

MpiSession::~MpiSession() {
  if (g_initialised) MPI_Finalize();
}

bool MpiAllOk(bool ok) {
  if (MpiSize() <= 1) return ok;
  int mine = ok ? 1 : 0, all = 0;
  Check(MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD), "MPI_Allreduce");
  return all != 0;
}

std::vector<std::string> MpiBatchEvaluator::RunSerialised(std::size_t n, const std::string& payload,
                                                          const SerialRangeFn& range) const {
  if (MpiSize() <= 1 || MpiRank() != 0) return BatchEvaluator::RunSerialised(n, payload, range);
  std::lock_guard<std::mutex> lk(mu_);
  if (stopped_) throw std::runtime_error("MPI servers were already stopped");
  std::int64_t header[3] = {kRun, static_cast<std::int64_t>(n),
                            static_cast<std::int64_t>(payload.size())};
  Check(MPI_Bcast(header, 3, MPI_INT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast(header)");
  std::string p = payload;
  if (!p.empty())
    Check(MPI_Bcast(p.data(), static_cast<int>(p.size()), MPI_CHAR, 0, MPI_COMM_WORLD),
          "MPI_Bcast(payload)");
  std::vector<char> threw;
  std::vector<std::string> out = RunShare(n, payload, range, &threw);
  std::vector<std::string> errors(n);
  for (std::size_t i = 0; i < threw.size(); ++i)
    if (threw[i]) errors[i] = out[i].empty() ? "work item threw" : std::move(out[i]);
  // Rank 0's own share is already in place; gather the others' packed bytes.
  const int R = MpiSize();
  int zero = 0;
  std::vector<int> counts(static_cast<std::size_t>(R)), displs(static_cast<std::size_t>(R));
  Check(MPI_Gather(&zero, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
  long long total = 0;
  for (int r = 0; r < R; ++r) {
    displs[static_cast<std::size_t>(r)] = static_cast<int>(total);
    total += counts[static_cast<std::size_t>(r)];
  }
  std::string bytes(static_cast<std::size_t>(total), '\0');
  Check(MPI_Gatherv(nullptr, 0, MPI_CHAR, bytes.data(), counts.data(), displs.data(), MPI_CHAR, 0,
                    MPI_COMM_WORLD),
        "MPI_Gatherv");
  out.resize(n);
  std::size_t at = 0;
  for (std::size_t i = ShareBegin(n, 1); i < n; ++i) {
    if (at + 1 + sizeof(std::uint64_t) > bytes.size())
      throw std::runtime_error("MPI: truncated results from the server ranks");
    const char status = bytes[at];
    std::uint64_t len = 0;
    std::memcpy(&len, bytes.data() + at + 1, sizeof len);
    at += 1 + sizeof len;
    if (at + len > bytes.size()) throw std::runtime_error("MPI: truncated result bytes");
    (status ? errors[i] : out[i]) = bytes.substr(at, len);
    if (status && errors[i].empty()) errors[i] = "work item threw";
    at += len;
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!errors[i].empty()) throw std::runtime_error(errors[i]);
  return out;
}

void MpiBatchEvaluator::Serve(const SerialRangeFn& range) const {
  if (MpiSize() <= 1 || MpiRank() == 0) return;
  for (;;) {
    std::int64_t header[3] = {kStop, 0, 0};
    Check(MPI_Bcast(header, 3, MPI_INT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast(header)");
    if (header[0] != kRun) return;
    const std::size_t n = static_cast<std::size_t>(header[1]);
    std::string payload(static_cast<std::size_t>(header[2]), '\0');
    if (!payload.empty())
      Check(
          MPI_Bcast(payload.data(), static_cast<int>(payload.size()), MPI_CHAR, 0, MPI_COMM_WORLD),
          "MPI_Bcast(payload)");
    std::vector<char> threw;
    const std::vector<std::string> share = RunShare(n, payload, range, &threw);
    std::string packed;
    for (std::size_t i = 0; i < share.size(); ++i) PackItem(&packed, threw[i], share[i]);
    int count = static_cast<int>(packed.size());
    Check(MPI_Gather(&count, 1, MPI_INT, nullptr, 0, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
    Check(MPI_Gatherv(packed.data(), count, MPI_CHAR, nullptr, nullptr, nullptr, MPI_CHAR, 0,
                      MPI_COMM_WORLD),
          "MPI_Gatherv");
  }
}

void MpiBatchEvaluator::Stop() const {
  if (MpiSize() <= 1 || MpiRank() != 0) return;
  std::lock_guard<std::mutex> lk(mu_);
  if (stopped_) return;
  stopped_ = true;
  std::int64_t header[3] = {kStop, 0, 0};
  MPI_Bcast(header, 3, MPI_INT64_T, 0, MPI_COMM_WORLD);
}

#else  // no MPI: one rank; an MPI launch of several ranks is refused by MpiSession

MpiSession::MpiSession(int* argc, char*** argv) {
  (void)argc;
  (void)argv;
  if (!LaunchedByMpi()) return;
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* s = std::getenv(v); s && std::atoi(s) > 1)
      error_ = std::string("launched on ") + s +
               " MPI ranks, but this smctune was built without MPI (SMCTUNE_WITH_MPI)";
}

MpiSession::~MpiSession() = default;

bool MpiAllOk(bool ok) { return ok; }

std::vector<std::string> MpiBatchEvaluator::RunSerialised(std::size_t n, const std::string& payload,
                                                          const SerialRangeFn& range) const {
  return BatchEvaluator::RunSerialised(n, payload, range);
}

void MpiBatchEvaluator::Serve(const SerialRangeFn& range) const { (void)range; }

void MpiBatchEvaluator::Stop() const {}

#endif

}  // namespace smctune
