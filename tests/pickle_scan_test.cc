// The walk over a pickle's opcodes that runs before LibTorch's unpickler
// (model/pickle_scan.h): what a damaged pickle declares must fit the data.

#include "model/pickle_scan.h"

#include <gtest/gtest.h>

#include <string>

namespace gp {
namespace {

void check(const std::string& p) { check_pickle(p.data(), p.size()); }

TEST(PickleScan, AWellFormedPickleWalksToItsStop) {
  // {"a": "xy", "n": 5} as protocol 2 with memo puts: what LibTorch writes.
  check(
      std::string("\x80\x02}q\x00(X\x01\x00\x00\x00"
                  "aq\x01X\x02\x00\x00\x00xyq\x02"
                  "X\x01\x00\x00\x00nq\x03K\x05u.",
                  35));
  check(
      "\x80\x02"
      "cbuiltins\nset\n.");  // a GLOBAL's two lines
}

TEST(PickleScan, ALengthPastTheEndIsRefusedBeforeAnythingIsAllocated) {
  // BINUNICODE declaring 4278190083 bytes (what the fuzzer found).
  try {
    check(std::string("\x80\x02X\x03\x00\x00\xffxy.", 10));
    FAIL() << "accepted";
  } catch (const PickleError& e) {
    EXPECT_NE(std::string(e.what()).find("declares 4278190083 bytes"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(check(std::string("\x80\x02\x8e\xff\xff\xff\xff\xff\xff\xff\x7f.", 12)),
               PickleError);                                              // BINBYTES8
  EXPECT_THROW(check(std::string("\x80\x02X\x01\x00", 5)), PickleError);  // cut in its length
}

TEST(PickleScan, AHugeMemoIndexIsRefused) {
  EXPECT_THROW(check(std::string("\x80\x02K\x01r\x00\x00\x00\xf0.", 10)), PickleError);
}

TEST(PickleScan, APickleWithoutStopOrWithAnOpenLineIsRefused) {
  EXPECT_THROW(check(std::string("\x80\x02K\x01", 4)), PickleError);
  EXPECT_THROW(check("\x80\x02"
                     "cbuiltins\nset"),
               PickleError);
  EXPECT_THROW(check(""), PickleError);
}

}  // namespace
}  // namespace gp
