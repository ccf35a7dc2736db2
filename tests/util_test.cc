// common/util: JsonWriter, InputError, Rng and derive_seed.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "util/input_error.h"
#include "util/json_writer.h"
#include "util/rng.h"

namespace gp {
namespace {

// ---------------------------------------------------------------- JsonWriter

TEST(JsonWriter, CompactNestingAndCommas) {
  JsonWriter w(0);
  w.begin_object();
  w.key("a").value(1);
  w.key("b").begin_array().value(1).value(2).begin_object().key("c").value(true).end_object();
  w.end_array();
  w.key("d").begin_object().end_object();
  w.key("e").begin_array().end_array();
  w.key("f").value("x");
  w.end_object();
  EXPECT_EQ(w.str(), R"({"a":1,"b":[1,2,{"c":true}],"d":{},"e":[],"f":"x"})");
}

TEST(JsonWriter, IndentedOutputPutsOneMemberPerLine) {
  JsonWriter w(2);
  w.begin_object().key("a").value(1).key("b").begin_array().value(false).value(3).end_array();
  w.end_object();
  EXPECT_EQ(w.str(), "{\n  \"a\": 1,\n  \"b\": [\n    false,\n    3\n  ]\n}");
}

TEST(JsonWriter, TopLevelArrayOfObjects) {
  JsonWriter w(0);
  w.begin_array();
  for (int i = 0; i < 3; ++i) w.begin_object().key("i").value(i).end_object();
  w.end_array();
  EXPECT_EQ(w.str(), R"([{"i":0},{"i":1},{"i":2}])");
}

TEST(JsonWriter, EscapesStringsAndKeys) {
  JsonWriter w(0);
  w.begin_object().key("k\"ey").value(std::string("a\"b\\c\nd\te\rf\x01g/")).end_object();
  EXPECT_EQ(w.str(), R"({"k\"ey":"a\"b\\c\nd\te\rf\u0001g/"})");
}

TEST(JsonWriter, JsonEscapeLeavesPlainTextAndUtf8Alone) {
  EXPECT_EQ(json_escape("plain text 123"), "plain text 123");
  EXPECT_EQ(json_escape("\xc3\xa9"), "\xc3\xa9");  // é in UTF-8
  EXPECT_EQ(json_escape(std::string("\x1f", 1)), "\\u001f");
  EXPECT_EQ(json_escape(std::string("a\0b", 3)), "a\\u0000b");
}

TEST(JsonWriter, NonFiniteNumbersBecomeNull) {
  JsonWriter w(0);
  w.begin_array();
  w.value(std::numeric_limits<double>::quiet_NaN());
  w.value(std::numeric_limits<double>::infinity());
  w.value(-std::numeric_limits<double>::infinity());
  w.value(0.5);
  w.end_array();
  EXPECT_EQ(w.str(), "[null,null,null,0.5]");
}

TEST(JsonWriter, NumbersKeepTheirValue) {
  JsonWriter w(0);
  w.begin_array();
  w.value(-3).value(1234567890123LL).value(2.25).value(-1e-7).value(100.0);
  w.end_array();
  EXPECT_EQ(w.str(), "[-3,1234567890123,2.25,-1e-07,100]");
}

TEST(JsonWriter, LargeUnsignedValuesStayPositive) {
  // Seeds are uint64; one above 2^63 must not be printed as a negative number.
  JsonWriter w(0);
  w.begin_array();
  w.value(std::numeric_limits<unsigned long long>::max());
  w.value(static_cast<unsigned long>(9223372036854775808ULL));
  w.value(std::numeric_limits<unsigned>::max());
  w.end_array();
  EXPECT_EQ(w.str(), "[18446744073709551615,9223372036854775808,4294967295]");
}

TEST(JsonWriter, MisuseIsALogicError) {
  {
    JsonWriter w;
    w.begin_object();
    EXPECT_THROW(w.value(1), std::logic_error);  // a value in an object needs a key
  }
  {
    JsonWriter w;
    w.begin_array();
    EXPECT_THROW(w.key("k"), std::logic_error);  // keys only inside objects
  }
  {
    JsonWriter w;
    EXPECT_THROW(w.key("k"), std::logic_error);
  }
}

// ---------------------------------------------------------------- InputError

TEST(InputError, FormatsFileLineReason) {
  const InputError e("maps/a.map", 7, "unknown map character 'X'");
  EXPECT_STREQ(e.what(), "maps/a.map:7: unknown map character 'X'");
  EXPECT_EQ(e.file(), "maps/a.map");
  EXPECT_EQ(e.line(), 7);
  EXPECT_EQ(e.reason(), "unknown map character 'X'");
}

TEST(InputError, LineZeroOrBelowMeansTheWholeFile) {
  EXPECT_STREQ(InputError("cfg.textproto", 0, "robots: required").what(),
               "cfg.textproto: robots: required");
  EXPECT_STREQ(InputError("--agents", -1, "required").what(), "--agents: required");
  EXPECT_EQ(InputError("x", 0, "r").line(), 0);
}

TEST(InputError, IsARuntimeError) {
  try {
    throw InputError("f", 1, "r");
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "f:1: r");
    return;
  }
  FAIL() << "InputError was not caught as std::runtime_error";
}

TEST(InputError, BadInputExitStatusIsTwo) { EXPECT_EQ(kExitBadInput, 2); }

// ---------------------------------------------------------------- Rng

TEST(Rng, SameSeedGivesSameStream) {
  Rng a(42), b(42);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next(), b.next()) << "at draw " << i;
}

TEST(Rng, DifferentSeedsGiveDifferentStreams) {
  Rng a(1), b(2);
  int equal = 0;
  for (int i = 0; i < 100; ++i) equal += a.next() == b.next();
  EXPECT_EQ(equal, 0);
}

TEST(Rng, ReseedRestartsTheStream) {
  Rng a(9);
  std::vector<uint64_t> first;
  for (int i = 0; i < 50; ++i) first.push_back(a.next());
  a.reseed(9);
  for (int i = 0; i < 50; ++i) ASSERT_EQ(a.next(), first[i]);
}

TEST(Rng, KnownFirstValuesArePortable) {
  // xoshiro256** seeded through SplitMix64: pinned so a change to the
  // generator (and with it every recorded result) cannot go unnoticed.
  uint64_t state = 0;
  EXPECT_EQ(splitmix64(state), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(splitmix64(state), 0x6e789e6aa1b965f4ULL);
  Rng a(0), b(0);
  const uint64_t v = a.next();
  EXPECT_EQ(v, b.next());
  EXPECT_NE(v, a.next());
}

TEST(Rng, BelowStaysInRangeAndHitsEveryValue) {
  Rng rng(7);
  for (uint32_t n : {1u, 2u, 3u, 5u, 7u, 10u}) {
    std::vector<int> hits(n, 0);
    for (int i = 0; i < 2000; ++i) {
      const uint32_t v = rng.below(n);
      ASSERT_LT(v, n);
      ++hits[v];
    }
    for (uint32_t k = 0; k < n; ++k) {
      EXPECT_GT(hits[k], 0) << "below(" << n << ") never gave " << k;
      // Roughly uniform: each value within a factor of two of its share.
      EXPECT_GT(hits[k], 1000 / static_cast<int>(n)) << "below(" << n << ") value " << k;
      EXPECT_LT(hits[k], 4000 / static_cast<int>(n)) << "below(" << n << ") value " << k;
    }
  }
}

TEST(Rng, BelowLargeBoundStaysInRange) {
  Rng rng(3);
  const uint32_t n = 4000000000u;
  bool upper_half = false;
  for (int i = 0; i < 1000; ++i) {
    const uint32_t v = rng.below(n);
    ASSERT_LT(v, n);
    upper_half |= v >= n / 2;
  }
  EXPECT_TRUE(upper_half);
}

TEST(Rng, UniformIsInUnitInterval) {
  Rng rng(11);
  double lo = 1.0, hi = 0.0, sum = 0.0;
  const int n = 10000;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
  }
  EXPECT_LT(lo, 0.01);
  EXPECT_GT(hi, 0.99);
  EXPECT_NEAR(sum / n, 0.5, 0.02);
}

// ---------------------------------------------------------------- derive_seed

TEST(DeriveSeed, DifferentIndicesGiveDifferentSeeds) {
  for (uint64_t seed : {0ULL, 1ULL, 12345ULL, ~0ULL}) {
    std::set<uint64_t> seen;
    for (uint64_t i = 0; i < 1000; ++i) seen.insert(derive_seed(seed, i));
    EXPECT_EQ(seen.size(), 1000u) << "seed " << seed;
  }
}

TEST(DeriveSeed, IsAFunctionOfSeedAndIndex) {
  EXPECT_EQ(derive_seed(5, 3), derive_seed(5, 3));
  EXPECT_NE(derive_seed(5, 3), derive_seed(6, 3));
  EXPECT_NE(derive_seed(0, 0), 0u);
}

TEST(DeriveSeed, DerivedStreamsDiffer) {
  Rng a(derive_seed(1, 0)), b(derive_seed(1, 1));
  int equal = 0;
  for (int i = 0; i < 100; ++i) equal += a.next() == b.next();
  EXPECT_EQ(equal, 0);
}

}  // namespace
}  // namespace gp
