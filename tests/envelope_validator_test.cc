// Receive-side checks without DDS: each rule, the order they apply in, and
// per-writer sequence tracking.

#include "transport/envelope_validator.h"

#include <gtest/gtest.h>

namespace gp::transport {
namespace {

class EnvelopeValidatorTest : public ::testing::Test {
 protected:
  EnvelopeView good(uint64_t sequence, uint64_t writer = 1) const {
    EnvelopeView e;
    e.run_id = "run";
    e.sender_id = "actor-1";
    e.sequence = sequence;
    e.kind = proto::PAYLOAD_TRAJECTORY;
    e.payload_size = 100;
    e.writer = writer;
    return e;
  }
  uint64_t count(const char* name) const { return counters.snapshot().at(name); }

  ReceiveCounters counters;
  EnvelopeValidator validator{"run", proto::PAYLOAD_TRAJECTORY, 1000, counters};
};

TEST_F(EnvelopeValidatorTest, InOrderSamplesPass) {
  for (uint64_t s = 1; s <= 5; ++s) EXPECT_TRUE(validator.admit(good(s)));
  EXPECT_EQ(count("gap"), 0u);
  EXPECT_EQ(count("duplicate"), 0u);
}

TEST_F(EnvelopeValidatorTest, EachRejectionHasItsReason) {
  EnvelopeView e = good(1);
  e.payload_size = 1001;
  EXPECT_FALSE(validator.admit(e));
  e = good(1);
  e.run_id = "other";
  EXPECT_FALSE(validator.admit(e));
  e = good(1);
  e.kind = 42;
  EXPECT_FALSE(validator.admit(e));
  e.kind = proto::PAYLOAD_UNKNOWN;
  EXPECT_FALSE(validator.admit(e));
  e.kind = proto::PAYLOAD_WEIGHTS;
  EXPECT_FALSE(validator.admit(e));
  EXPECT_FALSE(validator.admit(good(0)));
  EXPECT_EQ(count("oversize"), 1u);
  EXPECT_EQ(count("run_id"), 1u);
  EXPECT_EQ(count("unknown_kind"), 2u);
  EXPECT_EQ(count("wrong_kind"), 1u);
  EXPECT_EQ(count("malformed"), 1u);
}

TEST_F(EnvelopeValidatorTest, PayloadAtTheLimitPasses) {
  EnvelopeView e = good(1);
  e.payload_size = 1000;
  EXPECT_TRUE(validator.admit(e));
}

TEST_F(EnvelopeValidatorTest, OversizeIsCheckedBeforeEverythingElse) {
  EnvelopeView e = good(1);
  e.payload_size = 5000;
  e.run_id = "other";
  e.kind = 42;
  EXPECT_FALSE(validator.admit(e));
  EXPECT_EQ(count("oversize"), 1u);
  EXPECT_EQ(count("run_id"), 0u);
}

TEST_F(EnvelopeValidatorTest, GapsCountMissingSamplesDuplicatesAndLateOnesAreDropped) {
  EXPECT_TRUE(validator.admit(good(1)));
  EXPECT_TRUE(validator.admit(good(4)));  // 2 and 3 missing
  EXPECT_FALSE(validator.admit(good(4)));
  EXPECT_FALSE(validator.admit(good(2)));  // late: reordered or replayed
  EXPECT_FALSE(validator.admit(good(3)));
  EXPECT_TRUE(validator.admit(good(5)));
  EXPECT_EQ(count("gap"), 2u);
  EXPECT_EQ(count("duplicate"), 1u);
  EXPECT_EQ(count("reordered"), 2u);
}

TEST_F(EnvelopeValidatorTest, RejectedSamplesDoNotAdvanceTheSequence) {
  EXPECT_TRUE(validator.admit(good(1)));
  EnvelopeView e = good(2);
  e.run_id = "other";
  EXPECT_FALSE(validator.admit(e));
  EXPECT_TRUE(validator.admit(good(2)));
  EXPECT_EQ(count("gap"), 0u);
}

TEST_F(EnvelopeValidatorTest, EachWriterHasItsOwnSequenceAndALateStartIsNoGap) {
  EXPECT_TRUE(validator.admit(good(1, 1)));
  EXPECT_TRUE(validator.admit(good(50, 2)));  // a reader joining late sees 50 first
  EXPECT_TRUE(validator.admit(good(2, 1)));
  EXPECT_TRUE(validator.admit(good(51, 2)));
  EXPECT_TRUE(validator.admit(good(1, 3)));  // a restarted sender is a new writer
  EXPECT_EQ(count("gap"), 0u);
  EXPECT_EQ(count("duplicate"), 0u);
}

}  // namespace
}  // namespace gp::transport
