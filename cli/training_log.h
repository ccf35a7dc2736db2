#pragma once
// Training logs read back for plotting: a run's metrics.jsonl (one learner
// Status per line), a packaged policy's curve.jsonl (`graphprox package`) or
// any such .jsonl file, reduced to one row per point of the learning curve.

#include <map>
#include <string>
#include <vector>

namespace gp::cli {

// One status row: its numeric fields (null, "NaN" and "Infinity" become
// NaN; other strings and objects are left out) and where it came from.
struct LogRow {
  int line = 0;
  std::map<std::string, double> fields;

  // NaN when the row has no such number.
  double get(const std::string& key) const;
};

struct TrainingLog {
  std::string path;          // the .jsonl file read
  std::vector<LogRow> rows;  // in env_steps order, one per env_steps value
  int superseded = 0;        // rows replaced by a resumed learner's
  bool skipped_truncated = false;
};

// The log a plot argument names: PATH itself when it is a file, else
// PATH/metrics.jsonl, else PATH/curve.jsonl. Throws InputError naming PATH
// when there is none.
std::string find_training_log(const std::string& path);

// The rows of the log at `path`, cleaned up the way the learner writes them:
//  - a resumed learner (restarted from a checkpoint) logs env_steps that go
//    back; its rows supersede the earlier ones at or beyond that env_steps;
//  - a row at the same env_steps as the one before it is dropped: the learner
//    publishes a status every second but trains in steps, so such a row adds
//    no training and would draw a vertical jump (its samples/s is 0; the
//    first status of a resumed learner has zero losses);
// A line that is not JSON throws InputError with the file and line, except
// the file's last line, which a live run may be writing: it is skipped with a
// warning. So does a JSON line that is not an object with a numeric
// env_steps, and a file without any row.
TrainingLog read_training_log(const std::string& path);

// Whether the row's episode metrics (success, return, makespan, collisions)
// mean anything: they are rolling means over finished episodes, and 0 until
// the first one ends.
bool has_episodes(const LogRow& row);

// Whether the row's learner metrics (losses, entropy, KL, samples/s) come
// from a PPO update of this learner process: 0 before its first one.
bool has_update(const LogRow& row);

}  // namespace gp::cli
