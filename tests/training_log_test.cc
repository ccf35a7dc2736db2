// Training logs read back for `graphprox plot` (cli/training_log.h): resumes,
// repeated statuses, rows without episodes or updates, truncated and broken
// lines.

#include "cli/training_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "test_support.h"

namespace gp::cli {
namespace {

namespace fs = std::filesystem;

const fs::path kData = fs::path(GRAPHPROX_SOURCE_DIR) / "tests" / "data" / "plot";

std::vector<double> column(const TrainingLog& log, const std::string& key) {
  std::vector<double> out;
  for (const LogRow& r : log.rows) out.push_back(r.get(key));
  return out;
}

using TrainingLogTest = test::TempDirTest;

TEST_F(TrainingLogTest, FindsTheLogOfARunFolderAPackageOrAFile) {
  EXPECT_EQ(find_training_log((kData / "resumed-run").string()),
            (kData / "resumed-run" / "metrics.jsonl").string());
  EXPECT_EQ(find_training_log((kData / "old-package").string()),
            (kData / "old-package" / "curve.jsonl").string());
  EXPECT_EQ(find_training_log((kData / "live.jsonl").string()), (kData / "live.jsonl").string());
  const InputError none = test::expect_input_error([&] { find_training_log(path("nowhere")); });
  EXPECT_EQ(none.file(), path("nowhere"));
  write("empty-run/config.textproto", "");
  const InputError empty = test::expect_input_error([&] { find_training_log(path("empty-run")); });
  EXPECT_NE(std::string(empty.what()).find("metrics.jsonl"), std::string::npos);
}

TEST_F(TrainingLogTest, AResumedLearnersRowsSupersedeTheEarlierOnes) {
  const TrainingLog log = read_training_log((kData / "resumed-run" / "metrics.jsonl").string());
  // Line 3 repeats line 2's env_steps; lines 5 and 6 (3000, 4000) come before
  // the resume from the 3000-step checkpoint at line 7.
  EXPECT_EQ(column(log, "env_steps"), (std::vector<double>{0, 1000, 2000, 3000, 4000, 5000}));
  std::vector<int> lines;
  for (const LogRow& r : log.rows) lines.push_back(r.line);
  EXPECT_EQ(lines, (std::vector<int>{1, 2, 4, 7, 8, 9}));
  EXPECT_EQ(log.superseded, 2);
  EXPECT_FALSE(log.skipped_truncated);
  EXPECT_DOUBLE_EQ(log.rows[1].get("samples_per_s"), 1000);  // not the repeat's 0
  EXPECT_DOUBLE_EQ(log.rows[4].get("success_rate"), 80);     // the resumed learner's
  // null and "NaN" are NaN; strings and objects are not numbers.
  EXPECT_TRUE(std::isnan(log.rows[4].get("entropy")));
  EXPECT_TRUE(std::isnan(log.rows[5].get("approx_kl")));
  EXPECT_TRUE(std::isnan(log.rows[0].get("phase")));
  EXPECT_EQ(log.rows[0].fields.count("dropped"), 0u);
}

TEST_F(TrainingLogTest, EpisodeAndUpdateMetricsOnlyWhereTheyMeanSomething) {
  const TrainingLog log = read_training_log((kData / "resumed-run" / "metrics.jsonl").string());
  std::vector<bool> episodes, updates;
  for (const LogRow& r : log.rows) {
    episodes.push_back(has_episodes(r));
    updates.push_back(has_update(r));
  }
  EXPECT_EQ(episodes, (std::vector<bool>{false, false, true, false, true, true}));
  // The waiting row (no update yet) and the resumed learner's first status.
  EXPECT_EQ(updates, (std::vector<bool>{false, true, true, false, true, true}));
}

TEST_F(TrainingLogTest, OldCurvesWithoutEpisodesUseMakespan) {
  const TrainingLog log = read_training_log((kData / "old-package" / "curve.jsonl").string());
  ASSERT_EQ(log.rows.size(), 4u);
  std::vector<bool> episodes;
  for (const LogRow& r : log.rows) episodes.push_back(has_episodes(r));
  EXPECT_EQ(episodes, (std::vector<bool>{false, false, true, true}));
  EXPECT_TRUE(has_update(log.rows[0]));
}

TEST_F(TrainingLogTest, ALastLineCutShortIsSkipped) {
  const TrainingLog log = read_training_log((kData / "live.jsonl").string());
  EXPECT_EQ(column(log, "env_steps"), (std::vector<double>{1000, 2000}));
  EXPECT_TRUE(log.skipped_truncated);
}

TEST_F(TrainingLogTest, ABrokenLineBeforeTheLastIsAnErrorWithItsLine) {
  const std::string broken = (kData / "broken.jsonl").string();
  const InputError e = test::expect_input_error([&] { read_training_log(broken); });
  EXPECT_EQ(e.file(), broken);
  EXPECT_EQ(e.line(), 3);
  // Blank lines count for the line number but are not rows.
  const std::string gaps = write("gaps.jsonl", "{\"env_steps\":1}\n\n{\"env_steps\":2\n{}\n");
  EXPECT_EQ(test::expect_input_error([&] { read_training_log(gaps); }).line(), 3);
}

TEST_F(TrainingLogTest, RowsThatAreNotStatusesAreErrorsEvenLast) {
  for (const std::string& text :
       {std::string("{\"env_steps\":1}\n[1, 2]\n"), std::string("{\"env_steps\":1}\n{\"a\":1}\n"),
        std::string("{\"env_steps\":1}\n{\"env_steps\":\"2\"}\n")}) {
    const std::string p = write("rows.jsonl", text);
    const InputError e = test::expect_input_error([&] { read_training_log(p); });
    EXPECT_EQ(e.line(), 2) << text;
  }
}

TEST_F(TrainingLogTest, EmptyAndMissingLogsAreErrors) {
  const std::string empty = write("empty.jsonl", "");
  EXPECT_EQ(test::expect_input_error([&] { read_training_log(empty); }).file(), empty);
  const std::string blank = write("blank.jsonl", "\n  \n");
  EXPECT_EQ(test::expect_input_error([&] { read_training_log(blank); }).file(), blank);
  const std::string only_cut = write("cut.jsonl", "{\"env_st");
  EXPECT_EQ(test::expect_input_error([&] { read_training_log(only_cut); }).file(), only_cut);
  EXPECT_EQ(test::expect_input_error([&] { read_training_log(path("missing.jsonl")); }).file(),
            path("missing.jsonl"));
}

}  // namespace
}  // namespace gp::cli
