#pragma once
// Tasks: where each robot starts and where it must go, as node ids. A
// TaskSource makes the task of episode e deterministically from its seed, so
// every method in an evaluation sees the same tasks.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "util/rng.h"
#include "warehouse/grid_map.h"
#include "warehouse/movingai.h"

namespace gp {

struct Task {
  std::vector<int32_t> starts;
  std::vector<int32_t> goals;
  int num_robots() const { return static_cast<int>(starts.size()); }
};

class TaskSource {
 public:
  virtual ~TaskSource() = default;
  virtual int num_robots() const = 0;
  // Fills `out` (reusing its storage) with the task of `episode`.
  virtual void make(uint64_t episode, Task& out) = 0;
  virtual std::string describe() const = 0;
  virtual std::unique_ptr<TaskSource> clone() const = 0;
};

// What the built-in sources share: the map, the robot count (at least 1,
// else std::invalid_argument) and the seed that episode seeds derive from.
class SeededTaskSource : public TaskSource {
 public:
  int num_robots() const override { return robots_; }

 protected:
  SeededTaskSource(std::shared_ptr<const GridMap> map, int robots, uint64_t seed);

  std::shared_ptr<const GridMap> map_;
  int robots_;
  uint64_t seed_;
};

// Distinct starts and distinct goals drawn uniformly from the map's largest
// connected component; no robot's goal is its own start.
class RandomTaskSource final : public SeededTaskSource {
 public:
  // Throws std::invalid_argument if the component has fewer than
  // max(2, robots) nodes.
  RandomTaskSource(std::shared_ptr<const GridMap> map, int robots, uint64_t seed);
  void make(uint64_t episode, Task& out) override;
  std::string describe() const override;
  std::unique_ptr<TaskSource> clone() const override;

 private:
  std::vector<int32_t> pool_;  // scratch copy of the component, shuffled in place
};

// Rows of a validated MovingAI scenario: episode 0 takes the first `robots`
// rows, later episodes a seeded draw of `robots` distinct rows.
class ScenarioTaskSource final : public SeededTaskSource {
 public:
  // Validates the scenario against the map (InputError on a bad row) and
  // throws std::invalid_argument if it has fewer than `robots` rows.
  ScenarioTaskSource(std::shared_ptr<const GridMap> map, Scenario scen, int robots, uint64_t seed);
  void make(uint64_t episode, Task& out) override;
  std::string describe() const override;
  std::unique_ptr<TaskSource> clone() const override;

 private:
  Scenario scen_;
  std::vector<int32_t> starts_, goals_;  // node ids of every row
  std::vector<int32_t> rows_;            // scratch permutation
};

// The same starts every episode (a Robot Runners agents file); the goals
// equal the starts, for a lifelong goal source to replace.
class FixedStartsTaskSource final : public TaskSource {
 public:
  FixedStartsTaskSource(std::vector<int32_t> starts, std::string origin);
  int num_robots() const override { return static_cast<int>(starts_.size()); }
  void make(uint64_t episode, Task& out) override;
  std::string describe() const override;
  std::unique_ptr<TaskSource> clone() const override;

 private:
  std::vector<int32_t> starts_;
  std::string origin_;
};

}  // namespace gp
