#include "tractionlab/study/sweep_shard.hpp"

#include <charconv>
#include <cstdlib>
#include <cstring>
#include <algorithm>
#include <filesystem>

#include "tractionlab/io/read_file.hpp"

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
                     "with --shard I/" + std::to_string(n) + ", or plan the list once before submitting: tractionlab sweep ... --plan "
                     "LIST (it writes OUT/shard-map.txt, which every task then reads; README, Sweeps)");
  Shard sh{(i - m) / st, n};
  if (sh.count < 1 || i < m || sh.index < 0 || sh.index >= sh.count)
    throw SweepError(what + ": the task's slice " + std::to_string(sh.index) + "/" + std::to_string(sh.count) +
                     " is out of range (expected --array=0-(N-1), or a contiguous range with SLURM_ARRAY_TASK_MIN)");
  return sh;
}

std::string shard_map_path(const std::string& out) { return out + "/shard-map.txt"; }

std::vector<long> parse_array_spec(const std::string& spec) {
  auto bad = [&](const std::string& why) -> SweepError {
    return SweepError("--plan " + spec + ": " + why + " (expected Slurm's --array syntax: 1,3,5 or 0-15:2,20 with an optional %K)");
  };
  std::string s = spec;
  if (const auto pct = s.find('%'); pct != std::string::npos) {
    long k = 0;
    const std::string t = s.substr(pct + 1);
    const auto r = std::from_chars(t.data(), t.data() + t.size(), k);
    if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size() || k < 1) throw bad("malformed throttle %" + t);
    s = s.substr(0, pct);
  }
  auto num = [&](const std::string& t) {
    long v = -1;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size() || v < 0) throw bad("'" + t + "' is not a task id");
    return v;
  };
  std::vector<long> ids;
  std::size_t at = 0;
  while (at <= s.size()) {
    const auto comma = s.find(',', at);
    const std::string item = s.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    at = comma == std::string::npos ? s.size() + 1 : comma + 1;
    const auto dash = item.find('-');
    if (dash == std::string::npos) {
      ids.push_back(num(item));
      continue;
    }
    const auto colon = item.find(':', dash);
    const long a = num(item.substr(0, dash));
    const long b = num(item.substr(dash + 1, colon == std::string::npos ? std::string::npos : colon - dash - 1));
    const long st = colon == std::string::npos ? 1 : num(item.substr(colon + 1));
    if (b < a) throw bad("range " + item + " runs backwards");
    if (st < 1) throw bad("step 0 in " + item);
    if ((b - a) / st + 1 + static_cast<long>(ids.size()) > 10000000) throw bad("more than 1e7 tasks");
    for (long v = a; v <= b; v += st) ids.push_back(v);
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  if (ids.empty()) throw bad("no task");
  return ids;
}

std::string shard_map_text(const std::string& array, const std::vector<long>& ids) {
  std::string o = "# tractionlab shard map (sweep --plan): the slice of each task of --array=" + array + "\n";
  o += "array " + array + "\ncount " + std::to_string(ids.size()) + "\n";
  for (std::size_t i = 0; i < ids.size(); ++i) o += std::to_string(ids[i]) + " " + std::to_string(i) + "/" + std::to_string(ids.size()) + "\n";
  return o;
}

std::optional<Shard> shard_from_environment(const std::string& out) {
  const std::string path = shard_map_path(out);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return shard_from_environment();
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  if (!id || !count) return std::nullopt;
  std::string text;
  try {
    text = io::read_file(path);
  } catch (const io::IoError& e) {
    throw SweepError(path + ": cannot read the shard map (" + e.what() + ")");
  }
  // Lines: the comment, "array SPEC", "count N", then N lines "TASK_ID I/N".
  std::size_t line = 0, at = 0;
  long n = -1, expect_index = 0;
  std::string array;
  std::optional<Shard> mine;
  auto bad = [&](const std::string& why) {
    return SweepError(path + ":" + std::to_string(line) + ":1: " + why + " (expected a map written by sweep --plan)");
  };
  auto whole = [](const std::string& t, long& v) {
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    return !t.empty() && r.ec == std::errc() && r.ptr == t.data() + t.size();
  };
  while (at < text.size()) {
    const auto nl = text.find('\n', at);
    const std::string l = text.substr(at, nl == std::string::npos ? std::string::npos : nl - at);
    at = nl == std::string::npos ? text.size() : nl + 1;
    ++line;
    if (line == 1) {
      if (l.rfind("# tractionlab shard map", 0) != 0) throw bad("not a shard map");
      continue;
    }
    if (line == 2) {
      if (l.rfind("array ", 0) != 0) throw bad("no 'array' line");
      array = l.substr(6);
      continue;
    }
    if (line == 3) {
      if (l.rfind("count ", 0) != 0 || !whole(l.substr(6), n) || n < 1) throw bad("no 'count N' line");
      continue;
    }
    const auto sp = l.find(' '), slash = l.find('/');
    long tid = 0, idx = 0, cnt = 0;
    if (sp == std::string::npos || slash == std::string::npos || slash < sp || !whole(l.substr(0, sp), tid) ||
        !whole(l.substr(sp + 1, slash - sp - 1), idx) || !whole(l.substr(slash + 1), cnt) || cnt != n || idx != expect_index)
      throw bad("malformed line '" + l + "'");
    ++expect_index;
    if (std::to_string(tid) == id) mine = Shard{idx, cnt};
  }
  if (n < 1 || expect_index != n) throw bad("the map lists " + std::to_string(expect_index) + " tasks, its count says " + std::to_string(n));
  if (std::to_string(n) != count)
    throw SweepError(path + ": planned for --array=" + array + " (" + std::to_string(n) + " tasks), but this array has SLURM_ARRAY_TASK_COUNT=" +
                     count + "; plan again with this array's --array (sweep --plan) or remove the map");
  if (!mine)
    throw SweepError(path + ": task SLURM_ARRAY_TASK_ID=" + id + " is not in the map planned for --array=" + array +
                     "; plan again with this array's --array (sweep --plan)");
  return mine;
}

std::vector<std::size_t> shard_positions(std::size_t n_runs, const Shard& shard) {
  std::vector<std::size_t> out;
  for (std::size_t i = static_cast<std::size_t>(shard.index); i < n_runs; i += static_cast<std::size_t>(shard.count))
    out.push_back(i);
  return out;
}

}  // namespace tl::sweep
