// The refusal vocabulary (transport/drop_reason.h): one name per reason,
// counts by name with zeros left out, transport counts under their prefix.

#include "transport/drop_reason.h"

#include <gtest/gtest.h>

#include <set>

namespace gp {
namespace {

TEST(DropReason, EveryReasonHasItsOwnName) {
  std::set<std::string> names;
  for (int i = 0; i < kDropReasons; ++i) names.insert(drop_reason_name(static_cast<DropReason>(i)));
  EXPECT_EQ(names.size(), static_cast<size_t>(kDropReasons));
  EXPECT_EQ(names.count("?"), 0u);
  EXPECT_STREQ(drop_reason_name(DropReason::kQueueFull), "queue_full");
  EXPECT_STREQ(drop_reason_name(DropReason::kWeightsInvalid), "weights_invalid");
}

TEST(DropReason, CountsAddOnlyWhatHappened) {
  DropCounts counts;
  counts.add(DropReason::kStale, 2);
  counts.add(DropReason::kFuture);
  std::map<std::string, uint64_t> out = {{"stale", 5}};  // an earlier leg's
  counts.add_to(out);
  EXPECT_EQ(out, (std::map<std::string, uint64_t>{{"future", 1}, {"stale", 7}}));
}

TEST(DropReason, TransportCountsCarryTheirPrefixWithoutAcceptedOrZeros) {
  std::map<std::string, uint64_t> out;
  add_transport_drops({{"accepted", 9}, {"gap", 0}, {"malformed", 2}}, out);
  EXPECT_EQ(out, (std::map<std::string, uint64_t>{{"transport_malformed", 2}}));
  EXPECT_EQ(transport_drop_name(transport::ReceiveEvent::kGap), "transport_gap");
  EXPECT_TRUE(is_transport_drop("transport_gap"));
  EXPECT_FALSE(is_transport_drop("stale"));
}

}  // namespace
}  // namespace gp
