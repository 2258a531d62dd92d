// Candidate lists with the diversity rule (core/graph/candidate_paths.hpp), checked on
// seeded random road graphs against a brute-force reading of the rule over the 4k best paths:
// every taken path shares at most the allowed share with each taken before it (and with the
// paths it is an alternative to), and every better path left out breaks that rule; lists are
// nested in k. The shared share itself against a hand-made case.
#include <gtest/gtest.h>

#include <sstream>

#include "core/graph/candidate_paths.hpp"
#include "core/model/scenario_io.hpp"
#include "test_support.hpp"

namespace cti {
namespace {

CandidatePath polyline(std::vector<RoadVertexId> vertices, std::vector<Vec2> points) {
  CandidatePath c;
  c.vertices = std::move(vertices);
  c.waypoints = std::move(points);
  c.length = polyline_length(c.waypoints);
  return c;
}

TEST(CandidatePaths, SharedShareCountsEdgesInEitherDirection) {
  // a: 0 -(3 m)- 1 -(4 m)- 2 -(5 m)- 3; b uses 2-1 (reversed) and 3-4.
  const CandidatePath a = polyline({0, 1, 2, 3}, {Vec2(0, 0), Vec2(3, 0), Vec2(3, 4), Vec2(8, 4)});
  const CandidatePath b = polyline({5, 2, 1, 6}, {Vec2(0, 9), Vec2(3, 4), Vec2(3, 0), Vec2(9, 9)});
  EXPECT_DOUBLE_EQ(shared_length_share(a, b), 4.0 / 12.0);
  EXPECT_DOUBLE_EQ(shared_length_share(a, a), 1.0);
  const CandidatePath none = polyline({7, 8}, {Vec2(0, 0), Vec2(1, 0)});
  EXPECT_DOUBLE_EQ(shared_length_share(a, none), 0.0);
}

bool same_path(const CandidatePath& a, const CandidatePath& b) { return a.vertices == b.vertices; }

TEST(CandidatePaths, DiverseListsFollowTheRuleOverThePool) {
  int lists = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const Scenario s = testing_support::random_scenario(seed, 30, 2, 6);
    std::vector<Vec2> starts;
    for (const VehicleSpec& v : s.vehicles) starts.push_back(v.start);
    const RoadGraph g = build_road_graph(s, s.known_threats(), starts);
    for (double overlap : {0.5, 0.8}) {
      for (int vehicle = 0; vehicle < 2; ++vehicle) {
        std::ostringstream tag;
        tag << "seed " << seed << ", overlap " << overlap << ", vehicle " << vehicle;
        const int k = 6;
        const std::vector<CandidatePath> pool = candidate_paths(g, vehicle, 4 * k);
        const std::vector<CandidatePath> taken = diverse_candidate_paths(g, vehicle, k, overlap);
        ASSERT_LE(taken.size(), static_cast<size_t>(k)) << tag.str();
        // Brute force over the pool: walk it in order, and say for each path whether it is
        // taken; the taken ones must be exactly the list (in order).
        size_t next = 0;
        for (const CandidatePath& c : pool) {
          if (next == taken.size() && taken.size() == static_cast<size_t>(k)) break;
          bool clash = false;
          for (size_t j = 0; j < next; ++j) clash = clash || shared_length_share(c, taken[j]) > overlap;
          if (clash) continue;
          ASSERT_LT(next, taken.size()) << tag.str() << ": a path that keeps the rule was left out";
          EXPECT_TRUE(same_path(c, taken[next])) << tag.str() << ": path " << next << " is not the next that keeps the rule";
          ++next;
        }
        EXPECT_EQ(next, taken.size()) << tag.str();
        // Nested in k: the list for a smaller k is a prefix of this one.
        const std::vector<CandidatePath> fewer = diverse_candidate_paths(g, vehicle, 3, overlap);
        ASSERT_LE(fewer.size(), taken.size()) << tag.str();
        for (size_t j = 0; j < fewer.size(); ++j) EXPECT_TRUE(same_path(fewer[j], taken[j])) << tag.str();
        // Alternatives to the k best keep the rule against them too.
        const std::vector<CandidatePath> best = candidate_paths(g, vehicle, k);
        const std::vector<CandidatePath> alt = alternative_candidate_paths(g, vehicle, k, overlap, best);
        for (const CandidatePath& c : alt)
          for (const CandidatePath& b : best) EXPECT_LE(shared_length_share(c, b), overlap) << tag.str();
        ++lists;
      }
    }
  }
  EXPECT_EQ(lists, 48);
}

TEST(CandidatePaths, OverlapOneIsTheKBest) {
  const Scenario s = testing_support::random_scenario(3, 30, 1, 8);
  const RoadGraph g = build_road_graph(s, s.known_threats(), {s.vehicles[0].start});
  const std::vector<CandidatePath> a = candidate_paths(g, 0, 8), b = diverse_candidate_paths(g, 0, 8, 1.0);
  ASSERT_EQ(a.size(), b.size());
  for (size_t j = 0; j < a.size(); ++j) EXPECT_TRUE(same_path(a[j], b[j]));
  EXPECT_TRUE(alternative_candidate_paths(g, 0, 8, 1.0, a).empty());
}

}  // namespace
}  // namespace cti
