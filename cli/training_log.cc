#include "cli/training_log.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "util/input_error.h"
#include "util/json_reader.h"

namespace gp::cli {
namespace {

namespace fs = std::filesystem;

// A row's numbers; throws InputError when it is not a status row.
LogRow to_row(const Json& j, const std::string& path, int line) {
  if (j.type != Json::Type::kObject) throw InputError(path, line, "not a JSON object");
  LogRow row;
  row.line = line;
  for (const auto& [key, v] : j.object) {
    if (v.type == Json::Type::kNumber) {
      row.fields[key] = v.number;
    } else if (v.type == Json::Type::kNull ||
               (v.type == Json::Type::kString &&
                (v.string == "NaN" || v.string == "Infinity" || v.string == "-Infinity"))) {
      row.fields[key] = NAN;  // JSON has no NaN; writers use null or these strings
    }
  }
  if (!std::isfinite(row.get("env_steps")))
    throw InputError(path, line, "env_steps: missing or not a number");
  return row;
}

}  // namespace

double LogRow::get(const std::string& key) const {
  const auto it = fields.find(key);
  return it == fields.end() ? NAN : it->second;
}

std::string find_training_log(const std::string& path) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) return path;
  if (!fs::is_directory(path, ec)) throw InputError(path, 0, "no such file or folder");
  for (const char* name : {"metrics.jsonl", "curve.jsonl"}) {
    const fs::path p = fs::path(path) / name;
    if (fs::is_regular_file(p, ec)) return p.string();
  }
  throw InputError(path, 0,
                   "holds neither metrics.jsonl (a run folder) nor curve.jsonl (a packaged "
                   "policy)");
}

TrainingLog read_training_log(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open the training log");
  std::vector<std::pair<int, std::string>> lines;
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") != std::string::npos) lines.emplace_back(line_no, line);
  }
  TrainingLog log;
  log.path = path;
  for (size_t i = 0; i < lines.size(); ++i) {
    const auto& [no, text] = lines[i];
    Json j;
    try {
      j = parse_json(text);
    } catch (const JsonError& e) {
      if (i + 1 < lines.size()) throw InputError(path, no, e.what());
      spdlog::warn("{}:{}: skipping the last line, cut short ({}); is the run still writing it?",
                   path, no, e.what());
      log.skipped_truncated = true;
      break;
    }
    LogRow row = to_row(j, path, no);
    const double x = row.get("env_steps");
    std::vector<LogRow>& rows = log.rows;
    if (!rows.empty() && x < rows.back().get("env_steps")) {
      // A resumed learner: what it logs from here replaces the rows at or
      // beyond its checkpoint's env_steps.
      while (!rows.empty() && rows.back().get("env_steps") >= x) {
        rows.pop_back();
        ++log.superseded;
      }
    } else if (!rows.empty() && x == rows.back().get("env_steps")) {
      continue;
    }
    rows.push_back(std::move(row));
  }
  if (log.rows.empty()) throw InputError(path, 0, "holds no status rows");
  return log;
}

bool has_episodes(const LogRow& row) {
  const double episodes = row.get("episodes");
  if (!std::isnan(episodes)) return episodes > 0;
  // Older curve.jsonl files (graphprox package before it kept `episodes`):
  // a finished episode's makespan is at least 1, so 0 means none yet.
  return row.get("makespan") != 0;
}

bool has_update(const LogRow& row) {
  if (row.get("updates") == 0) return false;
  // curve.jsonl has no `updates`; a resumed learner reports 0 for all of
  // these until its first update, which a real update never gives.
  return !(row.get("policy_loss") == 0 && row.get("value_loss") == 0 && row.get("entropy") == 0);
}

}  // namespace gp::cli
