#pragma once
// Brute-force optimal MAPF for tiny instances: Dijkstra over joint states
// (every robot's node), with the simulator's rules written out again
// independently: no two robots on one node, no swaps, following and
// rotations allowed, a robot on its goal is done and stays. The cost is the
// sum of arrival steps. Returns -1 if there is no solution.

#include <algorithm>
#include <functional>
#include <map>
#include <queue>
#include <vector>

#include "warehouse/grid_map.h"
#include "warehouse/tasks.h"

namespace gp::test {

inline long joint_optimal_soc(const GridMap& map, const Task& task) {
  const int n = task.num_robots();
  using State = std::vector<int>;
  std::map<State, long> best;
  using Entry = std::pair<long, State>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const State start(task.starts.begin(), task.starts.end());
  best[start] = 0;
  open.push({0, start});
  while (!open.empty()) {
    auto [cost, s] = open.top();
    open.pop();
    if (best[s] < cost) continue;
    int active = 0;
    for (int i = 0; i < n; ++i) active += s[i] != task.goals[i];
    if (active == 0) return cost;
    // Enumerate joint actions of the robots not yet done.
    std::vector<int> choice(n, 0);
    while (true) {
      State next(n);
      bool legal = true;
      for (int i = 0; i < n && legal; ++i) {
        if (s[i] == task.goals[i]) {
          legal = choice[i] == 0;
          next[i] = s[i];
        } else {
          next[i] = map.next(s[i], choice[i]);
          legal = next[i] >= 0;
        }
      }
      for (int i = 0; i < n && legal; ++i) {
        for (int j = i + 1; j < n && legal; ++j) {
          if (next[i] == next[j]) legal = false;
          if (next[i] == s[j] && next[j] == s[i] && s[i] != s[j]) legal = false;
        }
      }
      if (legal) {
        const long c = cost + active;
        auto it = best.find(next);
        if (it == best.end() || it->second > c) {
          best[next] = c;
          open.push({c, next});
        }
      }
      int k = 0;
      while (k < n && ++choice[k] == kNumActions) choice[k++] = 0;
      if (k == n) break;
    }
  }
  return -1;
}

}  // namespace gp::test
