#include "avoidlab/mpi/mpi_runs.h"

#include <fmt/format.h>
#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include "avoidlab/common/byte_stream.h"
#include "avoidlab/config/config_io.h"
#include "avoidlab/record/record_codec.h"
#include "avoidlab/study/monte_carlo.h"

namespace avoidlab {
namespace {

// Messages between rank 0 and a worker rank. Each starts with the job id
// (one job = one RunMonteCarloRuns call), except kShutdown.
enum Tag : int {
  kJob = 1,       // 0 -> k: threads, config
  kRequest = 2,   // k -> 0: give me runs
  kChunk = 3,     // 0 -> k: (position, run) pairs; none = no more work
  kResult = 4,    // k -> 0: position, then the encoded result
  kStop = 5,      // 0 -> k: start no new run
  kJobEnd = 6,    // k -> 0: nothing of this job is left on rank k
  kShutdown = 7,  // 0 -> k: exit with this status
};

// How long a rank sleeps when it has nothing to do: polling, not blocking
// receives, which spin a core in Open MPI.
constexpr auto kIdlePoll = std::chrono::microseconds(200);

// The most runs in one chunk.
constexpr std::size_t kMaxChunk = 128;

int g_rank = 0;
int g_size = 1;
bool g_initialised = false;

[[noreturn]] void Fatal(const std::string& message) {
  std::fprintf(stderr, "avoidlab: rank %d: %s; ending the MPI job\n", g_rank,
               message.c_str());
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::_Exit(1);
}

// Every MPI call goes through this: MPI_ERRORS_RETURN is set, so a failure
// comes back here, is named and ends the job.
void Check(int code, const char* call) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  if (MPI_Error_string(code, text, &length) != MPI_SUCCESS) length = 0;
  Fatal(
      fmt::format("MPI error in {}: {} (a tuning journal written so far "
                  "stays resumable with --resume)",
                  call, std::string_view(text, length)));
}

// A message being read: a short message ends the job.
class Cursor {
 public:
  explicit Cursor(std::string_view in) : in_(in) {}
  template <typename T>
  T Get() {
    T v{};
    if (!in_.Get(v)) Fatal("a truncated message");
    return v;
  }
  std::string Text() {
    std::string s;
    if (!in_.Text(s)) Fatal("a truncated message");
    return s;
  }
  std::string_view rest() const { return in_.rest(); }

 private:
  ByteReader in_;
};

void Send(int to, Tag tag, const std::string& bytes) {
  if (bytes.size() > static_cast<std::size_t>(INT_MAX)) {
    Fatal(fmt::format("a message of {} bytes (at most {})", bytes.size(),
                      INT_MAX));
  }
  Check(MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, to,
                 tag, MPI_COMM_WORLD),
        "MPI_Send");
}

struct Message {
  int from = 0;
  int tag = 0;
  std::string bytes;
};

// A waiting message from `from` (MPI_ANY_SOURCE: anyone), if there is one.
std::optional<Message> Poll(int from) {
  int flag = 0;
  MPI_Status status;
  Check(MPI_Iprobe(from, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status),
        "MPI_Iprobe");
  if (!flag) return std::nullopt;
  int count = 0;
  Check(MPI_Get_count(&status, MPI_BYTE, &count), "MPI_Get_count");
  Message m;
  m.from = status.MPI_SOURCE;
  m.tag = status.MPI_TAG;
  m.bytes.resize(static_cast<std::size_t>(count));
  Check(MPI_Recv(m.bytes.data(), count, MPI_BYTE, m.from, m.tag, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE),
        "MPI_Recv");
  return m;
}

// A run that threw is a failed run like in one process (runs.csv is the
// same); under MPI the rank that ran it is named on rank 0's stderr too.
void ReportException(const EpisodeResult& r, int rank) {
  if (r.failure_code != FailureCode::kException) return;
  std::fprintf(stderr, "\navoidlab: run %llu failed on rank %d: %s\n",
               static_cast<unsigned long long>(r.run), rank, r.reason.c_str());
}

// Rank 0's side: the executor RunMonteCarloRuns hands its runs to.
class MpiRunExecutor final : public RunExecutor {
 public:
  MpiRunExecutor(int size, int per_node) : size_(size), per_node_(per_node) {}
  int processes() const override { return size_; }
  int processes_per_node() const override { return per_node_; }

  std::vector<EpisodeResult> Run(
      const Config& config, int threads, const MonteCarloCallbacks& callbacks,
      const std::vector<std::uint64_t>& runs) override;

 private:
  int size_;
  int per_node_;
  std::uint64_t job_ = 0;
};

std::vector<EpisodeResult> MpiRunExecutor::Run(
    const Config& config, int threads, const MonteCarloCallbacks& callbacks,
    const std::vector<std::uint64_t>& runs) {
  const std::uint64_t job = ++job_;
  const std::size_t n = runs.size();
  // As the thread pool: no more threads than runs.
  threads =
      std::max(1, static_cast<int>(std::min<std::size_t>(
                      static_cast<std::size_t>(ResolveThreadCount(threads)),
                      std::max<std::size_t>(n, 1))));
  {
    std::string bytes;
    ByteWriter b(bytes);
    b.Put(job).Put(static_cast<std::int32_t>(threads));
    b.Text(DumpConfigToml(config));
    for (int k = 1; k < size_; ++k) Send(k, kJob, bytes);
  }

  std::vector<EpisodeResult> results(n);
  std::vector<char> finished(n, 0);
  std::size_t done = 0;
  std::size_t next_in_order = 0;
  // Delivered on this (the calling) thread only, so the callbacks are
  // serialised.
  auto deliver = [&](std::size_t pos, EpisodeResult r, int rank) {
    if (pos >= n || finished[pos] || r.run != runs[pos]) {
      Fatal(fmt::format("rank {} returned an unexpected result (position {})",
                        rank, pos));
    }
    ReportException(r, rank);
    results[pos] = std::move(r);
    finished[pos] = 1;
    ++done;
    if (callbacks.on_run_done) callbacks.on_run_done(results[pos]);
    while (next_in_order < n && finished[next_in_order]) {
      if (callbacks.on_run_in_order) {
        callbacks.on_run_in_order(results[next_in_order]);
      }
      ++next_in_order;
    }
    if (callbacks.on_progress) {
      callbacks.on_progress(static_cast<long long>(done),
                            static_cast<long long>(n));
    }
  };

  // The positions not handed out yet; rank 0's threads and the chunks for
  // the other ranks take from the front.
  std::mutex mutex;
  std::size_t next = 0;
  bool stopped = false;
  std::deque<std::pair<std::size_t, EpisodeResult>> local_done;
  std::atomic<int> local_alive{0};

  auto local_worker = [&] {
    while (true) {
      std::size_t pos = 0;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (stopped || next >= n) break;
        pos = next++;
      }
      EpisodeResult r = RunMonteCarloEpisode(config, runs[pos]);
      std::lock_guard<std::mutex> lock(mutex);
      local_done.emplace_back(pos, std::move(r));
    }
    --local_alive;
  };
  local_alive = threads;
  std::vector<std::jthread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(local_worker);

  std::vector<char> ended(static_cast<std::size_t>(size_), 0);
  int workers_ended = 0;
  bool stop_sent = false;
  while (true) {
    bool busy = false;
    std::deque<std::pair<std::size_t, EpisodeResult>> mine;
    {
      std::lock_guard<std::mutex> lock(mutex);
      mine.swap(local_done);
    }
    for (auto& [pos, r] : mine) {
      deliver(pos, std::move(r), 0);
      busy = true;
    }
    if (!stop_sent && callbacks.stop_requested && callbacks.stop_requested()) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        stopped = true;
      }
      std::string bytes;
      ByteWriter b(bytes);
      b.Put(job);
      for (int k = 1; k < size_; ++k) {
        if (!ended[static_cast<std::size_t>(k)]) Send(k, kStop, bytes);
      }
      stop_sent = true;
    }
    while (std::optional<Message> m = Poll(MPI_ANY_SOURCE)) {
      busy = true;
      Cursor c(m->bytes);
      if (c.Get<std::uint64_t>() != job) {
        Fatal(fmt::format("rank {} sent a message of another job", m->from));
      }
      if (m->tag == kRequest) {
        const int their_threads = std::max(1, c.Get<std::int32_t>());
        std::string bytes;
        ByteWriter b(bytes);
        b.Put(job);
        std::lock_guard<std::mutex> lock(mutex);
        const std::size_t left = stopped ? 0 : n - next;
        // Guided: large chunks while much is left, single runs at the end
        // (failed runs stop early, so run times differ by 10x).
        // At most kMaxChunk runs keeps the reply under the eager limit of
        // the shared-memory transport (4 KiB), so this send never waits.
        const std::size_t chunk = std::min<std::size_t>(
            left,
            std::clamp<std::size_t>(
                left / (2 * static_cast<std::size_t>(size_)), 1,
                std::min<std::size_t>(
                    kMaxChunk, 2 * static_cast<std::size_t>(their_threads))));
        b.Put(static_cast<std::uint64_t>(chunk));
        for (std::size_t i = 0; i < chunk; ++i, ++next) {
          b.Put(static_cast<std::uint64_t>(next)).Put(runs[next]);
        }
        Send(m->from, kChunk, bytes);
      } else if (m->tag == kResult) {
        const auto pos = static_cast<std::size_t>(c.Get<std::uint64_t>());
        std::string_view bytes = c.rest();
        EpisodeResult r;
        if (!DecodeEpisodeResult(bytes, r) || !bytes.empty()) {
          Fatal(fmt::format("a malformed result from rank {}", m->from));
        }
        deliver(pos, std::move(r), m->from);
      } else if (m->tag == kJobEnd) {
        ended[static_cast<std::size_t>(m->from)] = 1;
        ++workers_ended;
      } else {
        Fatal(
            fmt::format("unexpected message {} from rank {}", m->tag, m->from));
      }
    }
    if (workers_ended == size_ - 1 && local_alive.load() == 0) {
      std::lock_guard<std::mutex> lock(mutex);
      if (local_done.empty()) break;
      continue;
    }
    if (!busy) std::this_thread::sleep_for(kIdlePoll);
  }
  pool.clear();  // joins (they have all ended)
  if (done < n) {
    std::vector<EpisodeResult> kept;
    for (std::size_t i = 0; i < n; ++i) {
      if (finished[i]) kept.push_back(std::move(results[i]));
    }
    return kept;
  }
  return results;
}

// A worker rank's part of one job.
void ServeJob(const Message& job_message) {
  Cursor c(job_message.bytes);
  const auto job = c.Get<std::uint64_t>();
  const int threads = std::max(1, static_cast<int>(c.Get<std::int32_t>()));
  const std::string config_text = c.Text();
  Config config;
  // The config must arrive exactly: it is read back and dumped again.
  if (Status s = ApplyTomlText(config_text, "rank 0's config", config);
      !s.ok() || DumpConfigToml(config) != config_text) {
    Fatal("rank 0's config did not read back identically: " + s.reason());
  }

  std::mutex mutex;
  std::condition_variable wake;
  std::deque<std::pair<std::uint64_t, std::uint64_t>> queue;  // pos, run
  bool no_more = false;
  std::deque<std::string> outbox;  // encoded kResult messages
  std::atomic<int> alive{threads};
  auto worker = [&] {
    while (true) {
      std::pair<std::uint64_t, std::uint64_t> item;
      {
        std::unique_lock<std::mutex> lock(mutex);
        wake.wait(lock, [&] { return no_more || !queue.empty(); });
        if (queue.empty()) break;
        item = queue.front();
        queue.pop_front();
      }
      const EpisodeResult r = RunMonteCarloEpisode(config, item.second);
      std::string bytes;
      ByteWriter b(bytes);
      b.Put(job).Put(item.first);
      EncodeEpisodeResult(r, bytes);
      std::lock_guard<std::mutex> lock(mutex);
      outbox.push_back(std::move(bytes));
    }
    --alive;
  };
  std::vector<std::jthread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);

  bool requested = false;
  while (true) {
    bool busy = false;
    std::deque<std::string> sending;
    bool want_more = false;
    {
      std::lock_guard<std::mutex> lock(mutex);
      sending.swap(outbox);
      want_more = !no_more && !requested &&
                  queue.size() < static_cast<std::size_t>(threads);
    }
    for (const std::string& s : sending) Send(0, kResult, s);
    busy = !sending.empty();
    if (want_more) {
      std::string bytes;
      ByteWriter b(bytes);
      b.Put(job).Put(static_cast<std::int32_t>(threads));
      Send(0, kRequest, bytes);
      requested = true;
    }
    while (std::optional<Message> m = Poll(0)) {
      busy = true;
      Cursor mc(m->bytes);
      if (m->tag != kChunk && m->tag != kStop) {
        Fatal(fmt::format("unexpected message {} during a job", m->tag));
      }
      if (mc.Get<std::uint64_t>() != job) continue;
      std::lock_guard<std::mutex> lock(mutex);
      if (m->tag == kStop) {
        no_more = true;
        queue.clear();
      } else {
        requested = false;
        const auto count = mc.Get<std::uint64_t>();
        if (count == 0) no_more = true;  // the queued runs still run
        for (std::uint64_t i = 0; i < count; ++i) {
          const auto pos = mc.Get<std::uint64_t>();
          queue.emplace_back(pos, mc.Get<std::uint64_t>());
        }
      }
      wake.notify_all();
    }
    if (!requested && alive.load() == 0) {
      std::lock_guard<std::mutex> lock(mutex);
      if (outbox.empty()) break;
      continue;
    }
    if (!busy) std::this_thread::sleep_for(kIdlePoll);
  }
  pool.clear();
  std::string bytes;
  ByteWriter b(bytes);
  b.Put(job);
  Send(0, kJobEnd, bytes);
}

std::optional<MpiRunExecutor> g_executor;

// Set by mpirun (Open MPI), srun with PMIx or PMI2, and MPICH's hydra.
bool LaunchedByMpi() {
  for (const char* name :
       {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(name)) return true;
  }
  return false;
}

}  // namespace

MpiWorld StartMpi(int& argc, char**& argv) {
  if (!LaunchedByMpi()) return {};
  int provided = 0;
  if (MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided) !=
      MPI_SUCCESS) {
    std::fprintf(stderr, "avoidlab: MPI_Init_thread failed\n");
    std::exit(1);
  }
  g_initialised = true;
  Check(MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN),
        "MPI_Comm_set_errhandler");
  Check(MPI_Comm_rank(MPI_COMM_WORLD, &g_rank), "MPI_Comm_rank");
  Check(MPI_Comm_size(MPI_COMM_WORLD, &g_size), "MPI_Comm_size");
  // Only the thread that called RunMonteCarloRuns (or ServeRuns) talks MPI.
  if (provided < MPI_THREAD_SERIALIZED && g_size > 1) {
    Fatal("the MPI library does not provide MPI_THREAD_SERIALIZED");
  }
  MPI_Comm node;
  Check(MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0,
                            MPI_INFO_NULL, &node),
        "MPI_Comm_split_type");
  int per_node = 1;
  Check(MPI_Comm_size(node, &per_node), "MPI_Comm_size");
  Check(MPI_Comm_free(&node), "MPI_Comm_free");
  if (g_rank == 0 && g_size > 1) {
    g_executor.emplace(g_size, per_node);
    SetRunExecutor(&*g_executor);
  }
  return {g_rank, g_size};
}

int ServeRuns() {
  // Rank 0 decides when to stop: mpirun and Slurm signal every rank, and
  // this rank only finishes the runs rank 0 has handed out.
  std::signal(SIGINT, SIG_IGN);
  std::signal(SIGTERM, SIG_IGN);
  int status = 0;
  try {
    while (true) {
      std::optional<Message> m = Poll(0);
      if (!m) {
        std::this_thread::sleep_for(kIdlePoll * 5);
        continue;
      }
      if (m->tag == kShutdown) {
        status = Cursor(m->bytes).Get<std::int32_t>();
        break;
      }
      if (m->tag == kJob) {
        ServeJob(*m);
      } else if (m->tag != kStop && m->tag != kChunk) {
        // A stop or an empty chunk of a job that has already ended here is
        // harmless; anything else is not.
        Fatal(fmt::format("unexpected message {} between jobs", m->tag));
      }
    }
  } catch (const std::exception& e) {
    Fatal(std::string("failed: ") + e.what());
  }
  Check(MPI_Finalize(), "MPI_Finalize");
  return status;
}

int FinishMpi(int status) {
  if (!g_initialised) return status;
  if (g_rank == 0) {
    SetRunExecutor(nullptr);
    std::string bytes;
    ByteWriter b(bytes);
    b.Put(static_cast<std::int32_t>(status));
    for (int k = 1; k < g_size; ++k) Send(k, kShutdown, bytes);
  }
  Check(MPI_Finalize(), "MPI_Finalize");
  return status;
}

}  // namespace avoidlab
