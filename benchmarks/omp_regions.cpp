// Where a run's threads wait: each OpenMP parallel region's wall time against the work its
// threads did, for the small scenes whose two-thread speed-up a profile alone does not explain
// (docs/performance.md, "Running the benchmarks"). Loaded into sphfsi with LD_PRELOAD by omp_regions.py,
// which names the regions; at exit it writes one line per region (outlined function), to the
// file $SPHFSI_OMP_REGIONS:
//   offset_in_executable calls wall_s busiest_thread_s all_threads_s start_lag_s
// wall: the master's time from entering the region to leaving it (start and join included);
// busiest: the sum over calls of the longest time a thread spent in the region's body;
// all: the sum of every thread's body time (the work); start lag: the sum over calls of the
// latest thread's delay from the region's start to its body's start.
// It wraps GOMP_parallel, GCC's entry to `#pragma omp parallel [for]`; nested regions are
// passed through uncounted.
#include <dlfcn.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>

namespace {

using Body = void (*)(void*);
using GompParallel = void (*)(Body, void*, unsigned, unsigned);

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

struct Totals {
  long calls = 0;
  double wall = 0, busiest = 0, all = 0, start_lag = 0;
};

constexpr int max_threads = 64;
std::map<Body, Totals> totals;
Body current = nullptr;  // the region being timed (only the outermost)
void* current_data = nullptr;
double region_start = 0;
std::array<double, max_threads> body_time{}, lag{};

void timed_body(void*) {
  const int t = omp_get_thread_num();
  const double start = now();
  current(current_data);
  if (t < max_threads) body_time[t] = now() - start, lag[t] = start - region_start;
}

struct Report {
  ~Report() {
    const char* path = std::getenv("SPHFSI_OMP_REGIONS");
    std::FILE* out = path ? std::fopen(path, "w") : stderr;
    if (!out) return;
    for (const auto& [body, s] : totals) {
      Dl_info info{};
      dladdr(reinterpret_cast<void*>(body), &info);
      std::fprintf(out, "%lx %ld %.6f %.6f %.6f %.6f\n",
                   static_cast<unsigned long>(reinterpret_cast<const char*>(body) - static_cast<const char*>(info.dli_fbase)),
                   s.calls, s.wall, s.busiest, s.all, s.start_lag);
    }
    if (out != stderr) std::fclose(out);
  }
} report;

}  // namespace

extern "C" void GOMP_parallel(Body body, void* data, unsigned threads, unsigned flags) {
  static const auto real = reinterpret_cast<GompParallel>(dlsym(RTLD_NEXT, "GOMP_parallel"));
  if (current) return real(body, data, threads, flags);
  current = body, current_data = data;
  body_time.fill(0.0), lag.fill(0.0);
  region_start = now();
  real(timed_body, nullptr, threads, flags);
  const double wall = now() - region_start;
  current = nullptr;
  Totals& s = totals[body];
  ++s.calls;
  s.wall += wall;
  double busiest = 0, latest = 0;
  for (int t = 0; t < max_threads; ++t) {
    s.all += body_time[t];
    busiest = std::max(busiest, body_time[t]);
    latest = std::max(latest, lag[t]);
  }
  s.busiest += busiest;
  s.start_lag += latest;
}
