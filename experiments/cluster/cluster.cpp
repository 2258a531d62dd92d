#include "experiments/cluster/cluster.hpp"

#include <fmt/format.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "experiments/records/host_name.hpp"
#include "experiments/records/run_record_json.hpp"

#ifdef CTI_HAVE_MPI
#include <mpi.h>
#endif

namespace cti {

bool built_with_mpi() {
#ifdef CTI_HAVE_MPI
  return true;
#else
  return false;
#endif
}

int announced_ranks() {
  // SLURM_STEP_NUM_TASKS is srun's (a batch script has SLURM_NTASKS, not this).
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE", "SLURM_STEP_NUM_TASKS"}) {
    if (const char* v = std::getenv(var)) {
      char* end = nullptr;
      const long n = std::strtol(v, &end, 10);
      if (end != v && n >= 1) return static_cast<int>(n);
    }
  }
  return 1;
}

namespace {

// FNV-1a over the case ids in order: two ranks that expand the experiment alike agree on it.
uint64_t cases_digest(const std::vector<ExperimentCase>& cases) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&](const std::string& s) {
    for (unsigned char ch : s) h = (h ^ ch) * 1099511628211ull;
    h = (h ^ 0xff) * 1099511628211ull;
  };
  for (const ExperimentCase& c : cases) mix(c.id);
  return h;
}

// A finished case on the wire: [u64 n][record line, n bytes] then per file [u64][path][u64][content].
void put_u64(std::string& out, uint64_t v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); }
void put_text(std::string& out, const std::string& s) {
  put_u64(out, s.size());
  out += s;
}
std::string encode_output(const CaseOutput& o) {
  std::string out;
  put_text(out, record_to_json_line(o.record));
  for (const auto& [path, content] : o.files) put_text(out, path), put_text(out, content);
  return out;
}
CaseOutput decode_output(const std::string& in) {
  size_t at = 0;
  auto text = [&]() {
    uint64_t n = 0;
    if (in.size() - at < sizeof n) throw std::runtime_error("a case record from a rank is cut short");
    std::memcpy(&n, in.data() + at, sizeof n);
    at += sizeof n;
    if (in.size() - at < n) throw std::runtime_error("a case record from a rank is cut short");
    std::string s = in.substr(at, n);
    at += n;
    return s;
  };
  CaseOutput o;
  o.record = record_from_json(text());
  while (at < in.size()) {
    std::string path = text();
    o.files.emplace_back(std::move(path), text());
  }
  return o;
}

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
constexpr double kHeartbeatS = 1.0;
constexpr auto kIdle = std::chrono::microseconds(200);     // waiting for a message that is due
constexpr auto kIdleMin = std::chrono::microseconds(50);   // rank 0's polling, from this
constexpr auto kIdleMax = std::chrono::microseconds(2000);  // to this

}  // namespace

#ifdef CTI_HAVE_MPI

namespace {

enum Tag : int { kHello = 1, kCase = 2, kResult = 3, kHeartbeat = 4, kStop = 5 };
// A stop's flags: the run ended early (an error on rank 0); leave without MPI_Finalize (a rank
// was lost, see ~Cluster).
constexpr int kStopAbort = 1, kStopWithoutFinalize = 2;

void check(int rc, const char* what) {
  if (rc == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int n = 0;
  MPI_Error_string(rc, text, &n);
  throw std::runtime_error(fmt::format("MPI: {} failed: {}", what, std::string(text, static_cast<size_t>(n))));
}

// A send that gives up after `timeout_s` (a peer that died never receives): false then.
bool send_within(const void* data, size_t bytes, int dest, int tag, double timeout_s) {
  if (bytes > static_cast<size_t>(std::numeric_limits<int>::max()))
    throw std::runtime_error(fmt::format("MPI: a message of {} bytes is beyond MPI's int count", bytes));
  MPI_Request req;
  check(MPI_Isend(data, static_cast<int>(bytes), MPI_BYTE, dest, tag, MPI_COMM_WORLD, &req), "MPI_Isend");
  const auto t0 = Clock::now();
  for (;;) {
    int done = 0;
    check(MPI_Test(&req, &done, MPI_STATUS_IGNORE), "MPI_Test");
    if (done) return true;
    if (seconds_since(t0) > timeout_s) {
      MPI_Request_free(&req);
      return false;
    }
    std::this_thread::sleep_for(kIdle);
  }
}

// The next message from `source` (or any), if one is waiting.
struct Message {
  int source = -1, tag = -1;
  std::string bytes;
};
bool receive_if_waiting(int source, Message& m) {
  int flag = 0;
  MPI_Status st;
  check(MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), "MPI_Iprobe");
  if (!flag) return false;
  int count = 0;
  check(MPI_Get_count(&st, MPI_BYTE, &count), "MPI_Get_count");
  m.source = st.MPI_SOURCE;
  m.tag = st.MPI_TAG;
  m.bytes.assign(static_cast<size_t>(count), '\0');
  check(MPI_Recv(m.bytes.data(), count, MPI_BYTE, m.source, m.tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
  return true;
}

uint64_t u64_at(const std::string& b, size_t i) {
  uint64_t v = 0;
  if (b.size() < (i + 1) * sizeof v) throw std::runtime_error("MPI: a message from a rank is cut short");
  std::memcpy(&v, b.data() + i * sizeof v, sizeof v);
  return v;
}

}  // namespace

struct Cluster::State {
  int rank = 0, size = 1, on_host = 1;
  std::string host;
  std::vector<std::string> hosts;
  std::vector<bool> released;  // rank 0: the ranks told to stop (or lost, or never waiting)
  bool lost_a_rank = false;    // rank 0: messages to it may never complete
  bool skip_finalize = false;  // a rank was lost: MPI_Finalize could wait for it forever
};

Cluster::Cluster() : s_(std::make_unique<State>()) {}

std::unique_ptr<Cluster> Cluster::join() {
  int provided = 0;
  // Funneled: only the thread that serves or works talks MPI; the jobs run cases.
  check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  std::unique_ptr<Cluster> c(new Cluster());
  State& s = *c->s_;
  check(MPI_Comm_rank(MPI_COMM_WORLD, &s.rank), "MPI_Comm_rank");
  check(MPI_Comm_size(MPI_COMM_WORLD, &s.size), "MPI_Comm_size");
  s.host = host_name();
  MPI_Comm local;
  check(MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &local), "MPI_Comm_split_type");
  check(MPI_Comm_size(local, &s.on_host), "MPI_Comm_size");
  MPI_Comm_free(&local);
  // Every rank's host name, for messages and the run's manifest.
  char name[256] = {0};
  std::strncpy(name, s.host.c_str(), sizeof name - 1);
  std::vector<char> all(static_cast<size_t>(s.size) * sizeof name);
  check(MPI_Allgather(name, sizeof name, MPI_CHAR, all.data(), sizeof name, MPI_CHAR, MPI_COMM_WORLD), "MPI_Allgather");
  std::vector<std::string> per_rank;
  for (int r = 0; r < s.size; ++r) per_rank.emplace_back(all.data() + static_cast<size_t>(r) * sizeof name);
  s.hosts = per_rank;
  s.released.assign(static_cast<size_t>(s.size), true);
  return c;
}

Cluster::~Cluster() {
  State& s = *s_;
  if (s.rank == 0)
    for (int r = 1; r < s.size; ++r)
      if (!s.released[static_cast<size_t>(r)]) {
        const int flags = kStopAbort | (s.lost_a_rank ? kStopWithoutFinalize : 0);
        send_within(&flags, sizeof flags, r, kStop, 5.0);
      }
  // In a launch that outlives a rank (mpirun --enable-recovery) MPI_Finalize can wait forever:
  // for messages sent to the dead rank to complete, or in its closing fence. Once a rank is
  // lost, every rank leaves without it: rank 0 after its last file, the others when released.
  if (s.lost_a_rank || s.skip_finalize) return;
  MPI_Finalize();
}

int Cluster::rank() const { return s_->rank; }
int Cluster::size() const { return s_->size; }
const std::string& Cluster::host() const { return s_->host; }
int Cluster::ranks_on_host() const { return s_->on_host; }
std::vector<std::string> Cluster::hosts() const {
  std::vector<std::string> out;
  for (const std::string& h : s_->hosts)
    if (std::find(out.begin(), out.end(), h) == out.end()) out.push_back(h);
  return out;
}

std::string Cluster::agree(const std::string& load_error, const std::vector<ExperimentCase>& cases) {
  State& s = *s_;
  // Each rank's digest (0: it could not load) and the length of its error text.
  const uint64_t mine[2] = {load_error.empty() ? cases_digest(cases) : 0, load_error.size()};
  std::vector<uint64_t> all(2 * static_cast<size_t>(s.size));
  check(MPI_Allgather(mine, 2, MPI_UINT64_T, all.data(), 2, MPI_UINT64_T, MPI_COMM_WORLD), "MPI_Allgather");
  std::vector<int> lengths(static_cast<size_t>(s.size)), offsets(static_cast<size_t>(s.size));
  int total = 0;
  for (int r = 0; r < s.size; ++r) {
    lengths[static_cast<size_t>(r)] = static_cast<int>(all[2 * static_cast<size_t>(r) + 1]);
    offsets[static_cast<size_t>(r)] = total;
    total += lengths[static_cast<size_t>(r)];
  }
  std::string texts(static_cast<size_t>(total), '\0');
  check(MPI_Gatherv(load_error.data(), static_cast<int>(load_error.size()), MPI_CHAR, texts.data(), lengths.data(),
                    offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD),
        "MPI_Gatherv");
  std::string problem;
  for (int r = 0; r < s.size && problem.empty(); ++r) {
    const size_t i = static_cast<size_t>(r);
    const std::string who = fmt::format("rank {} of {} (on {})", r, s.size, s.hosts[i]);
    if (all[2 * i] == 0)
      problem = s.rank == 0 ? fmt::format("{} could not load the experiment: {}", who,
                                          texts.substr(static_cast<size_t>(offsets[i]), static_cast<size_t>(lengths[i])))
                            : who + " could not load the experiment";
    else if (all[2 * i] != all[0] && all[0] != 0)
      problem = fmt::format(
          "{} expands the experiment to other cases than rank 0: every machine must see the same experiment and "
          "scenario files at the same path",
          who);
  }
  // With every rank in agreement the others now wait for cases: rank 0 must release them.
  if (problem.empty() && s.rank == 0) std::fill(s.released.begin() + 1, s.released.end(), false);
  return problem;
}

namespace {

// Rank 0's side: the other ranks as runners of cases.
class MpiRunners final : public RemoteCaseRunners {
 public:
  MpiRunners(Cluster::State& s, double timeout_s) : s_(s), timeout_s_(timeout_s) {}
  std::vector<RunnerStats> stats() const override { return stats_; }

  void serve(CaseHandout& handout, const std::function<void(const std::string&)>& note) override {
    struct Peer {
      bool hello = false, stopped = false, lost = false;
      size_t slots = 1;
      std::set<size_t> held;
      Clock::time_point heard, beat;
    };
    const auto t0 = Clock::now();
    std::vector<Peer> peers(static_cast<size_t>(s_.size));
    stats_.assign(static_cast<size_t>(std::max(0, s_.size - 1)), RunnerStats{});
    auto stat = [&](int r) -> RunnerStats& { return stats_[static_cast<size_t>(r - 1)]; };
    for (int r = 1; r < s_.size; ++r) {
      Peer& p = peers[static_cast<size_t>(r)];
      p.heard = p.beat = t0;
      p.stopped = s_.released[static_cast<size_t>(r)];
    }
    auto who = [&](int r) { return fmt::format("rank {} (on {})", r, s_.hosts[static_cast<size_t>(r)]); };
    auto lose = [&](int r, const std::string& why) {
      Peer& p = peers[static_cast<size_t>(r)];
      p.lost = true;
      stat(r).lost = true;
      s_.lost_a_rank = true;
      s_.released[static_cast<size_t>(r)] = true;
      std::string list;
      for (size_t k : p.held) list += (list.empty() ? "" : ", ") + std::to_string(k);
      for (size_t k : p.held) handout.give_back(k);
      note(fmt::format("{} {}: taken as lost; {}", who(r), why,
                       p.held.empty() ? std::string("it held no case")
                                      : fmt::format("its {} case{} (grid index {}) handed out again", p.held.size(),
                                                    p.held.size() == 1 ? "" : "s", list)));
      p.held.clear();
    };
    size_t all_slots = 0;  // of the ranks that said hello
    // A rank holds one case more than it runs while many are left, so that it never waits for
    // rank 0 between cases; near the end only what it runs, so that no case waits behind
    // another while a rank is idle.
    auto fill = [&](int r) {
      Peer& p = peers[static_cast<size_t>(r)];
      const size_t want = p.slots + (handout.remaining() > 2 * all_slots ? 1 : 0);
      while (!p.lost && p.held.size() < want) {
        const std::optional<size_t> k = handout.take();
        if (!k) break;
        const uint64_t msg[2] = {*k, handout.figure_kinds(*k).empty() ? 0u : 1u};
        if (!send_within(msg, sizeof msg, r, kCase, timeout_s_)) {
          p.held.insert(*k);
          lose(r, "did not take a case");
          return;
        }
        p.held.insert(*k);
      }
    };
    // Polling backs off while nothing comes, to a few hundred wake-ups a second: this thread
    // shares the machine with cases.
    auto idle = kIdleMin;
    for (;;) {
      bool busy = false;
      Message m;
      while (receive_if_waiting(MPI_ANY_SOURCE, m)) {
        busy = true;
        if (m.source <= 0 || m.source >= s_.size) continue;
        Peer& p = peers[static_cast<size_t>(m.source)];
        p.heard = Clock::now();
        if (m.tag == kHello && !p.lost) {
          p.hello = true;
          p.slots = std::max<uint64_t>(1, u64_at(m.bytes, 0));
          all_slots += p.slots;
          stat(m.source).jobs = static_cast<int>(p.slots);
          fill(m.source);
        } else if (m.tag == kResult) {
          CaseOutput out = decode_output(m.bytes);
          const size_t index = out.record.index;
          // From a rank taken as lost, the record still counts unless the case was recorded since.
          if (p.held.erase(index) == 0 && !p.lost) continue;
          if (handout.record(std::move(out))) ++stat(m.source).cases;
          fill(m.source);
        }
      }
      // Ranks are released together, once no case is left anywhere: until then an idle rank
      // may still get a lost rank's cases, and the stop can say whether a rank was lost.
      bool done = handout.remaining() == 0;
      for (int r = 1; r < s_.size; ++r) {
        Peer& p = peers[static_cast<size_t>(r)];
        if (p.stopped || p.lost) continue;
        if (p.hello && p.held.empty()) fill(r);
        if (p.lost) continue;
        if (seconds_since(p.heard) > timeout_s_) {
          lose(r, fmt::format("sent nothing for {:.0f} s", seconds_since(p.heard)));
          done = false;  // its cases are back in the queue
          continue;
        }
        if (seconds_since(p.beat) >= kHeartbeatS) {
          p.beat = Clock::now();
          send_within(nullptr, 0, r, kHeartbeat, 0.5);  // silence is what the peer checks
        }
        done = done && p.hello && p.held.empty();
      }
      if (done) {
        const int flags = s_.lost_a_rank ? kStopWithoutFinalize : 0;
        for (int r = 1; r < s_.size; ++r) {
          Peer& p = peers[static_cast<size_t>(r)];
          if (p.stopped || p.lost) continue;
          if (!send_within(&flags, sizeof flags, r, kStop, timeout_s_)) {
            lose(r, "did not take the stop");
            continue;
          }
          p.stopped = true;
          s_.released[static_cast<size_t>(r)] = true;
        }
        return;
      }
      if (busy) {
        idle = kIdleMin;
      } else {
        std::this_thread::sleep_for(idle);
        idle = std::min(kIdleMax, idle * 2);
      }
    }
  }

 private:
  Cluster::State& s_;
  double timeout_s_;
  std::vector<RunnerStats> stats_;
};

}  // namespace

std::unique_ptr<RemoteCaseRunners> Cluster::runners(double rank_timeout_s) {
  if (s_->rank != 0) throw std::logic_error("Cluster::runners: only rank 0 hands out cases");
  return std::make_unique<MpiRunners>(*s_, rank_timeout_s);
}

void Cluster::work(const Experiment& e, const std::vector<ExperimentCase>& cases, int jobs,
                            double rank_timeout_s) {
  if (s_->rank == 0) throw std::logic_error("Cluster::work: rank 0 hands out cases");
  jobs = std::max(1, jobs);
  // As in a one-process run: the jobs and their cases' parallel work share `jobs` threads.
  tbb::global_control cap(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(jobs));
  // The jobs take cases from `inbox` and put what they finish in `outbox`; this thread talks MPI.
  std::mutex mu;
  std::condition_variable cv, finished;  // a case for a job; a case back from one
  std::deque<std::pair<size_t, bool>> inbox;
  std::deque<std::string> outbox;
  bool closing = false;
  std::exception_ptr job_error;
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j)
    pool.emplace_back([&] {
      for (;;) {
        std::pair<size_t, bool> job;
        {
          std::unique_lock<std::mutex> lk(mu);
          cv.wait(lk, [&] { return closing || !inbox.empty(); });
          if (inbox.empty()) return;
          job = inbox.front();
          inbox.pop_front();
        }
        try {
          const ExperimentCase& c = cases.at(job.first);
          const std::vector<std::string> kinds = job.second ? e.case_figures.kinds : std::vector<std::string>{};
          std::string bytes = encode_output(run_case_output(e, c, kinds, jobs == 1));
          std::lock_guard<std::mutex> g(mu);
          outbox.push_back(std::move(bytes));
        } catch (...) {
          std::lock_guard<std::mutex> g(mu);
          if (!job_error) job_error = std::current_exception();
        }
        finished.notify_one();
      }
    });
  auto close_pool = [&] {
    {
      std::lock_guard<std::mutex> g(mu);
      closing = true;
      inbox.clear();
    }
    cv.notify_all();
    for (std::thread& t : pool) t.join();
  };
  try {
    const uint64_t slots = static_cast<uint64_t>(jobs);
    if (!send_within(&slots, sizeof slots, 0, kHello, rank_timeout_s))
      throw std::runtime_error(fmt::format("rank {}: rank 0 did not take this rank's hello in {:g} s", s_->rank, rank_timeout_s));
    auto heard = Clock::now(), beat = Clock::now();
    size_t held = 0;
    for (;;) {
      bool busy = false;
      Message m;
      while (receive_if_waiting(0, m)) {
        busy = true;
        heard = Clock::now();
        if (m.tag == kCase) {
          const size_t index = static_cast<size_t>(u64_at(m.bytes, 0));
          if (index >= cases.size())
            throw std::runtime_error(fmt::format("rank {}: rank 0 handed out case {} of a grid of {}", s_->rank, index, cases.size()));
          {
            std::lock_guard<std::mutex> g(mu);
            inbox.emplace_back(index, u64_at(m.bytes, 1) != 0);
          }
          cv.notify_one();
          ++held;
        } else if (m.tag == kStop) {
          int flags = 0;
          if (m.bytes.size() >= sizeof flags) std::memcpy(&flags, m.bytes.data(), sizeof flags);
          s_->skip_finalize = (flags & kStopWithoutFinalize) != 0;
          close_pool();
          return;
        }
      }
      std::string bytes;
      {
        std::lock_guard<std::mutex> g(mu);
        if (job_error) std::rethrow_exception(job_error);
        if (!outbox.empty()) bytes = std::move(outbox.front()), outbox.pop_front();
      }
      if (!bytes.empty()) {
        busy = true;
        if (!send_within(bytes.data(), bytes.size(), 0, kResult, rank_timeout_s))
          throw std::runtime_error(fmt::format("rank {}: rank 0 did not take a case's record in {:g} s", s_->rank, rank_timeout_s));
        --held;
        beat = Clock::now();
      }
      if (seconds_since(beat) >= kHeartbeatS) {
        beat = Clock::now();
        send_within(nullptr, 0, 0, kHeartbeat, rank_timeout_s);
      }
      if (seconds_since(heard) > rank_timeout_s)
        throw std::runtime_error(fmt::format("rank {} (on {}): rank 0 sent nothing for {:.0f} s; stopping", s_->rank,
                                             s_->host, seconds_since(heard)));
      if (busy) continue;
      std::unique_lock<std::mutex> lk(mu);
      if (held >= static_cast<size_t>(jobs) || !inbox.empty()) {
        // Every job has a case: nothing is due from rank 0 (a heartbeat at most) until one ends.
        finished.wait_for(lk, std::chrono::milliseconds(50), [&] { return !outbox.empty() || job_error; });
      } else {
        lk.unlock();
        std::this_thread::sleep_for(kIdle);  // a job is free: the next case is on its way
      }
    }
  } catch (...) {
    close_pool();
    throw;
  }
}

#else  // without MPI: there is no launch to join.

struct Cluster::State {};
Cluster::Cluster() : s_(std::make_unique<State>()) {}
Cluster::~Cluster() = default;
std::unique_ptr<Cluster> Cluster::join() {
  throw std::runtime_error("this cti was built without MPI (CTI_WITH_MPI=OFF): rebuild it with libopenmpi-dev installed");
}
int Cluster::rank() const { return 0; }
int Cluster::size() const { return 1; }
const std::string& Cluster::host() const {
  static const std::string h = host_name();
  return h;
}
int Cluster::ranks_on_host() const { return 1; }
std::vector<std::string> Cluster::hosts() const { return {host()}; }
std::string Cluster::agree(const std::string&, const std::vector<ExperimentCase>&) { return ""; }
std::unique_ptr<RemoteCaseRunners> Cluster::runners(double) { return nullptr; }
void Cluster::work(const Experiment&, const std::vector<ExperimentCase>&, int, double) {}

#endif

}  // namespace cti
