#include "tractionlab/study/sweep_merge.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>

#include "sweep_text.hpp"
#include "tractionlab/io/atomic_file.hpp"
#include "tractionlab/io/format.hpp"
#include "tractionlab/io/read_file.hpp"
#include "tractionlab/run/summary.hpp"
#include "tractionlab/sim/metrics.hpp"

namespace fs = std::filesystem;

namespace tl::sweep {

using detail::one_line;

namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) {
    if (c == '"') o += '"';
    o += c;
  }
  return o + "\"";
}

}  // namespace

namespace {

MergedRow folder_row(const RunSpec& r, const std::vector<std::string>& dirs) {
    MergedRow row;
    row.run = r;
    row.status = "missing";
    for (const auto& d : dirs) {
      const fs::path rd = fs::path(d) / "runs" / r.id;
      std::error_code ec;
      if (fs::is_regular_file(rd / "summary.json", ec)) {
        try {
          const YAML::Node s = YAML::Load(io::read_file((rd / "summary.json").string()));
          if (s.IsMap() && s["run"] && s["run"].IsScalar() && s["run"].Scalar() != r.id) {  // copied from another run's folder
            row.status = "error";
            row.error = (rd / "summary.json").string() + ": the summary of run " + s["run"].Scalar() + ", not of " + r.id;
            break;
          }
          row.status = s["status"].as<std::string>();
          if (s["message"]) row.error = one_line(s["message"].as<std::string>());
          for (const auto& c : s["expectations"]) {
            if (c["pass"].as<bool>()) continue;
            auto txt = [](const YAML::Node& v) { return v.IsNull() ? std::string("null") : v.Scalar(); };
            row.error += (row.error.empty() ? "" : "; ") + std::string("expectation failed: ") + c["metric"].Scalar() +
                         " = " + txt(c["value"]) + ", bound [" + txt(c["min"]) + ", " + txt(c["max"]) + "]";
          }
          for (const auto& name : metric_names()) {
            const YAML::Node v = s[name];
            row.metrics[name] = (!v || v.IsNull()) ? "" : v.Scalar();
          }
        } catch (const YAML::Exception& e) {
          row.status = "error";
          row.error = (rd / "summary.json").string() + ": unreadable (" + e.msg + ")";
        } catch (const io::IoError& e) {
          row.status = "error";
          row.error = e.what();
        }
        break;
      }
      if (fs::is_regular_file(rd / "error.txt", ec)) {
        row.status = "error";
        try {
          row.error = one_line(io::read_file((rd / "error.txt").string()));
        } catch (const io::IoError& e) {
          row.error = e.what();
        }
        break;
      }
    }
    return row;
}

}  // namespace

StoredResult stored_result(const RunResult& r) {
  StoredResult s;
  s.status = status_name(r.status);
  s.error = one_line(r.message);
  for (const auto& c : r.checks) {
    if (c.pass) continue;
    s.error += (s.error.empty() ? "" : "; ") + std::string("expectation failed: ") + c.bound.metric + " = " +
               io::json_number(c.value) + ", bound [" + io::json_number(c.bound.min) + ", " + io::json_number(c.bound.max) + "]";
  }
  for (const auto& name : metric_names()) {
    auto it = r.metrics.find(name);
    const bool has = it != r.metrics.end() && it->second && std::isfinite(*it->second);  // summary.json's null
    s.metrics.push_back(has ? it->second : std::nullopt);
  }
  return s;
}

RowSource::RowSource(const Manifest& m, std::vector<std::string> dirs) : m_(m), dirs_(std::move(dirs)) {
  if (m_.store == StoreKind::Sqlite) reader_ = std::make_unique<StoreReader>(dirs_, m_.text);
}

RowSource::~RowSource() = default;

void RowSource::for_each(const std::function<void(const MergedRow&)>& f, bool with_metrics) {
  if (!reader_) {
    for (const auto& r : m_.runs) f(folder_row(r, dirs_));
    return;
  }
  reader_->rewind();
  const auto& names = metric_names();
  MergedRow row;
  for (std::size_t i = 0; i < m_.size(); ++i) {
    row.run = m_.run(i);
    row.metrics.clear();
    if (auto s = reader_->get(i, row.run.id)) {
      row.status = s->status;
      row.error = s->error;
      if (s->status != "error" && with_metrics)
        for (std::size_t k = 0; k < names.size(); ++k)
          row.metrics[names[k]] = k < s->metrics.size() && s->metrics[k] ? io::shortest(*s->metrics[k]) : std::string();
    } else {
      row.status = "missing";
      row.error.clear();
    }
    f(row);
  }
}

std::vector<MergedRow> collect(const Manifest& m, const std::vector<std::string>& dirs) {
  std::vector<MergedRow> rows;
  RowSource src(m, dirs);
  src.for_each([&](const MergedRow& r) { rows.push_back(r); });
  return rows;
}

namespace {

std::string csv_header(const Manifest& m) {
  std::string o = "id,seed";
  for (const auto& c : m.columns) o += "," + csv_field(c);
  o += ",status,error";
  for (const auto& name : metric_names()) o += "," + name;
  return o + "\n";
}

void csv_row(std::string& o, const MergedRow& r) {
  o += csv_field(r.run.id) + "," + std::to_string(r.run.seed);
  for (const auto& [k, v] : r.run.values) o += "," + csv_field(v);
  o += "," + r.status + "," + csv_field(r.error);
  for (const auto& name : metric_names()) {
    auto it = r.metrics.find(name);
    o += "," + (it == r.metrics.end() ? std::string() : it->second);
  }
  o += "\n";
}

void count(SweepCounts& c, const MergedRow& r) {
  ++c.rows;
  c.missing += r.status == "missing";
  c.not_ok += r.status != "ok" && r.status != "missing";
}

}  // namespace

std::string sweep_csv(const Manifest& m, const std::vector<MergedRow>& rows) {
  std::string o = csv_header(m);
  for (const auto& r : rows) csv_row(o, r);
  return o;
}

SweepCounts count_rows(RowSource& src) {
  SweepCounts c;
  src.for_each([&](const MergedRow& r) { count(c, r); }, false);  // (the status alone)
  return c;
}

SweepCounts write_sweep_csv(RowSource& src, const std::string& path) {
  io::PendingFile f(path, io::Writers::Shared);
  SweepCounts c;
  std::string buf = csv_header(src.manifest());
  src.for_each([&](const MergedRow& r) {
    count(c, r);
    csv_row(buf, r);
    if (buf.size() > (1u << 16)) {
      f.stream() << buf;
      buf.clear();
    }
  });
  f.stream() << buf;
  f.commit();
  return c;
}

}  // namespace tl::sweep
