// Training floors without LibTorch: a floor survives the wire (and a damaged
// one is refused with what is wrong), the learner's floor cache rebuilds,
// checks and forgets floors, and an actor's per-episode draw of floor and
// robots stays in its ranges, replays from its seed and climbs its density
// curriculum only on measured success.

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>

#include "floors/episode_floors.h"
#include "floors/floor_cache.h"
#include "floors/floor_message.h"
#include "test_floors.h"
#include "warehouse/floor_families.h"

namespace gp {
namespace {

using graphprox::proto::Floor;

GridMap some_floor(uint64_t seed) { return generate_floor(FloorFamily::kWarehouse, 20, 17, seed); }

TEST(FloorMessage, RoundTripKeepsEveryCell) {
  const GridMap map = some_floor(3);
  Floor f;
  write_floor(map, &f);
  EXPECT_EQ(f.width(), 20u);
  EXPECT_EQ(f.height(), 17u);
  const GridMap back = read_floor(f);
  EXPECT_EQ(back.fingerprint(), map.fingerprint());
  EXPECT_EQ(back.name(), map.name());
  int stations = 0;
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      EXPECT_EQ(back.cell(x, y), map.cell(x, y));
      stations += map.cell(x, y) == Cell::kStation;
    }
  }
  EXPECT_GT(stations, 0) << "the warehouse family has stations: they must survive too";
}

TEST(FloorMessage, RefusesDamagedFloorsSayingWhat) {
  Floor f;
  write_floor(some_floor(4), &f);
  const auto refused = [](Floor g, const std::string& says) {
    try {
      read_floor(g);
      ADD_FAILURE() << "accepted a floor that should say: " << says;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  Floor g = f;
  g.set_width(0);
  refused(g, "0x17");
  g = f;
  g.set_height(5000);
  refused(g, "20x5000");
  g = f;
  g.mutable_cells()->pop_back();
  refused(g, "339 cells, expected 340");
  g = f;
  (*g.mutable_cells())[7] = 'x';
  refused(g, "cell 7");
}

TEST(FloorCache, RebuildsOnceChecksTheFingerprintAndForgetsTheOldest) {
  FloorCache cache(2);
  Floor a, b, c;
  const GridMap ma = some_floor(1), mb = some_floor(2), mc = some_floor(5);
  write_floor(ma, &a);
  write_floor(mb, &b);
  write_floor(mc, &c);
  std::string error;
  const auto first = cache.resolve(a, ma.fingerprint(), error);
  ASSERT_NE(first, nullptr) << error;
  EXPECT_EQ(cache.resolve(a, ma.fingerprint(), error), first) << "rebuilt a known floor";
  EXPECT_EQ(cache.resolve(b, ma.fingerprint(), error), nullptr) << "another floor under a's name";
  EXPECT_NE(error.find("fingerprint"), std::string::npos) << error;
  error.clear();
  EXPECT_EQ(cache.resolve(b, 12345, error), nullptr) << "a floor whose fingerprint is another";
  EXPECT_NE(error.find("fingerprint"), std::string::npos) << error;
  ASSERT_NE(cache.resolve(b, mb.fingerprint(), error), nullptr);
  ASSERT_NE(cache.find(ma.fingerprint()), nullptr);  // a is now the most recent
  ASSERT_NE(cache.resolve(c, mc.fingerprint(), error), nullptr);
  EXPECT_EQ(cache.size(), 2u);
  EXPECT_EQ(cache.find(mb.fingerprint()), nullptr) << "b was the least recently used";
  EXPECT_NE(cache.find(ma.fingerprint()), nullptr);
  Floor bad = a;
  bad.mutable_cells()->clear();
  EXPECT_EQ(cache.resolve(bad, 42, error), nullptr);
  EXPECT_NE(error.find("cells"), std::string::npos) << error;
}

TrainingFloorsConfig small_floors() { return test::small_floors(12, 24, 0.02, 0.2, 40); }

TEST(EpisodeFloors, DrawsInRangeAndReplaysFromItsSeed) {
  EpisodeFloors a(small_floors(), 9), b(small_floors(), 9), other(small_floors(), 10);
  std::set<uint64_t> fingerprints;
  int differs = 0;
  for (int d = 0; d < 60; ++d) {
    const EpisodeFloor fa = a.draw(), fb = b.draw(), fo = other.draw();
    ASSERT_EQ(fa.map->fingerprint(), fb.map->fingerprint());
    ASSERT_EQ(fa.robots, fb.robots);
    differs += fa.map->fingerprint() != fo.map->fingerprint();
    fingerprints.insert(fa.map->fingerprint());
    EXPECT_GE(fa.map->width(), 12);
    EXPECT_LE(fa.map->width(), 24);
    EXPECT_GE(fa.map->height(), 12);
    EXPECT_LE(fa.map->height(), 24);
    const int free = static_cast<int>(fa.map->component_nodes(fa.map->largest_component()).size());
    EXPECT_GE(fa.robots, 1);
    EXPECT_LE(fa.robots, 40);
    EXPECT_LE(fa.robots, free - 1);
    // Rounding aside, the density is within [min, max].
    EXPECT_LE(fa.robots, static_cast<int>(0.2 * free) + 1);
  }
  EXPECT_GT(fingerprints.size(), 50u);
  EXPECT_GT(differs, 50);
}

TEST(EpisodeFloors, CurriculumRisesOnlyOnSuccessAndStopsAtTheTop) {
  TrainingFloorsConfig c = small_floors();
  c.curriculum = true;
  c.curriculum_start = 0.05;
  c.curriculum_step = 0.05;
  c.curriculum_success = 90;
  c.curriculum_window = 10;
  EpisodeFloors f(c, 1);
  EXPECT_DOUBLE_EQ(f.density_bound(), 0.05);
  for (int e = 0; e < 100; ++e) f.record(80.0);
  EXPECT_DOUBLE_EQ(f.density_bound(), 0.05) << "80% success must not advance a 90% bar";
  // The window slides: four 100s beside six 80s average 88.
  for (int e = 0; e < 4; ++e) f.record(100.0);
  EXPECT_DOUBLE_EQ(f.density_bound(), 0.05) << "the last 10 episodes average 88%";
  f.record(100.0);
  EXPECT_NEAR(f.density_bound(), 0.10, 1e-12) << "the last 10 average 90%";
  for (int e = 0; e < 9; ++e) f.record(100.0);
  EXPECT_NEAR(f.density_bound(), 0.10, 1e-12) << "the window starts afresh after a rise";
  f.record(100.0);
  EXPECT_NEAR(f.density_bound(), 0.15, 1e-12);
  for (int e = 0; e < 1000; ++e) f.record(100.0);
  EXPECT_NEAR(f.density_bound(), 0.2, 1e-12);
  // Robots drawn at the low bound stay low.
  EpisodeFloors low(c, 2);
  for (int d = 0; d < 30; ++d) {
    const EpisodeFloor e = low.draw();
    const int free = static_cast<int>(e.map->component_nodes(e.map->largest_component()).size());
    EXPECT_LE(e.robots, static_cast<int>(0.05 * free) + 1);
  }
}

TEST(EpisodeFloors, LifelongFractionMarksThatShareHalfOfThemOnShelfFaces) {
  TrainingFloorsConfig c = small_floors();
  EpisodeFloors plain(c, 4);
  c.lifelong_fraction = 0.5;
  EpisodeFloors mixed(c, 4);
  int lifelong = 0, faces = 0;
  const int draws = 400;
  for (int d = 0; d < draws; ++d) {
    const EpisodeFloor p = plain.draw(), m = mixed.draw();
    // The floors and robot counts are the ones drawn without lifelong episodes.
    ASSERT_EQ(p.map->fingerprint(), m.map->fingerprint());
    ASSERT_EQ(p.robots, m.robots);
    EXPECT_FALSE(p.lifelong);
    EXPECT_FALSE(m.goals && !m.lifelong);
    lifelong += m.lifelong;
    if (!m.goals) continue;
    ++faces;
    ASSERT_EQ(m.goals->kind, GoalSourceKind::kGoalCells);
    for (const int32_t v : m.goals->goal_cells) EXPECT_EQ(m.map->node_type(v), NodeType::kPick);
  }
  EXPECT_NEAR(static_cast<double>(lifelong) / draws, 0.5, 0.08);
  EXPECT_NEAR(static_cast<double>(faces) / lifelong, 0.5, 0.12);
}

}  // namespace
}  // namespace gp
