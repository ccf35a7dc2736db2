// util/atomic_file: whole-file replacement, nothing left behind on failure.

#include "util/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "test_support.h"

namespace gp {
namespace {

class AtomicFileTest : public test::TempDirTest {
 protected:
  int entries() const {
    int n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir_)) ++n;
    return n;
  }
};

TEST_F(AtomicFileTest, WritesAndReplacesWholeFiles) {
  const std::string p = path("state.bin");
  write_file_atomically(p, std::string("first version\0with a zero byte", 30));
  EXPECT_EQ(read_file(p), std::string("first version\0with a zero byte", 30));
  write_file_atomically(p, "v2");
  EXPECT_EQ(read_file(p), "v2");
  EXPECT_EQ(entries(), 1);  // no temporary file left
}

TEST_F(AtomicFileTest, EmptyDataGivesAnEmptyFile) {
  write_file_atomically(path("empty"), "");
  EXPECT_EQ(read_file(path("empty")), "");
}

TEST_F(AtomicFileTest, FailureNamesThePathAndLeavesNothing) {
  const std::string p = path("missing/dir/state.bin");
  try {
    write_file_atomically(p, "data");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
  EXPECT_EQ(entries(), 0);
  EXPECT_THROW(read_file(path("nothing-here")), std::runtime_error);
}

}  // namespace
}  // namespace gp
