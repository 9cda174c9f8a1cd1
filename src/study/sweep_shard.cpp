#include "tractionlab/study/sweep_shard.hpp"

#include <charconv>
#include <cstdlib>
#include <cstring>

#include "tractionlab/study/sweep_spec.hpp"

namespace tl::sweep {

Shard parse_shard(const std::string& s) {
  const auto slash = s.find('/');
  Shard sh;
  bool ok = slash != std::string::npos;
  if (ok) {
    const std::string a = s.substr(0, slash), b = s.substr(slash + 1);
    auto r1 = std::from_chars(a.data(), a.data() + a.size(), sh.index);
    auto r2 = std::from_chars(b.data(), b.data() + b.size(), sh.count);
    ok = !a.empty() && !b.empty() && r1.ec == std::errc() && r1.ptr == a.data() + a.size() && r2.ec == std::errc() &&
         r2.ptr == b.data() + b.size();
  }
  if (!ok) throw SweepError("--shard " + s + ": expected I/N (for example --shard 0/4)");
  if (sh.count < 1 || sh.index < 0 || sh.index >= sh.count)
    throw SweepError("--shard " + s + ": expected 0 <= I < N (shards are numbered from 0)");
  return sh;
}

// Slurm describes an array task by its id and the array's MIN, MAX, STEP and
// COUNT. A range A-B:S (a throttle %K changes nothing here) is COUNT tasks MIN,
// MIN + STEP, ..., MAX: the task's slice is (ID - MIN) / STEP of COUNT. A list
// (--array=1,3,5) that is not such a range has no formula: refused with the fix.
std::optional<Shard> shard_from_environment() {
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  if (!id || !count) return std::nullopt;
  const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
  const char* max = std::getenv("SLURM_ARRAY_TASK_MAX");
  const char* step = std::getenv("SLURM_ARRAY_TASK_STEP");
  const std::string what = std::string("SLURM_ARRAY_TASK_ID=") + id + ", SLURM_ARRAY_TASK_COUNT=" + count +
                           (min ? std::string(", SLURM_ARRAY_TASK_MIN=") + min : std::string()) +
                           (max ? std::string(", SLURM_ARRAY_TASK_MAX=") + max : std::string()) +
                           (step ? std::string(", SLURM_ARRAY_TASK_STEP=") + step : std::string());
  long i = 0, n = 0, m = 0, mx = 0, st = 1;
  auto num = [](const char* s, long& v) {
    const auto r = std::from_chars(s, s + std::strlen(s), v);
    return r.ec == std::errc() && *r.ptr == '\0';
  };
  if (!num(id, i) || !num(count, n) || (min && !num(min, m)) || (max && !num(max, mx)) || (step && !num(step, st)))
    throw SweepError(what + ": expected whole numbers");
  if (st < 1) throw SweepError(what + ": expected SLURM_ARRAY_TASK_STEP >= 1");
  const bool range = (!max || (mx >= m && (mx - m) / st + 1 == n)) && (i - m) % st == 0;
  if (!range && n >= 1 && i >= m)
    throw SweepError(what + ": the array's task ids are not a range MIN-MAX:STEP of COUNT tasks (a list such as "
                     "--array=1,3,5), so no formula maps a task to its slice; submit a range instead (--array=0-" +
                     std::to_string(n - 1) + ", or A-B:S, with %K to throttle), or give each task its slice yourself "
                     "with --shard I/" + std::to_string(n) + " (README, Sweeps)");
  Shard sh{(i - m) / st, n};
  if (sh.count < 1 || i < m || sh.index < 0 || sh.index >= sh.count)
    throw SweepError(what + ": the task's slice " + std::to_string(sh.index) + "/" + std::to_string(sh.count) +
                     " is out of range (expected --array=0-(N-1), or a contiguous range with SLURM_ARRAY_TASK_MIN)");
  return sh;
}

std::vector<std::size_t> shard_positions(std::size_t n_runs, const Shard& shard) {
  std::vector<std::size_t> out;
  for (std::size_t i = static_cast<std::size_t>(shard.index); i < n_runs; i += static_cast<std::size_t>(shard.count))
    out.push_back(i);
  return out;
}

}  // namespace tl::sweep
