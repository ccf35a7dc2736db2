// util/child_process: exit statuses, signals, logs, environment, and no
// process left behind.

#include "util/child_process.h"

#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <sstream>

#include "test_support.h"

namespace gp {
namespace {

using std::chrono::milliseconds;

class ChildProcessTest : public test::TempDirTest {};

TEST_F(ChildProcessTest, ReportsTheExitStatus) {
  ChildProcess ok({"/bin/sh", "-c", "exit 0"});
  ChildProcess bad({"/bin/sh", "-c", "exit 7"});
  const auto a = ok.wait_for(milliseconds(10000));
  const auto b = bad.wait_for(milliseconds(10000));
  ASSERT_TRUE(a && b);
  EXPECT_TRUE(a->exited);
  EXPECT_EQ(a->status, 0);
  EXPECT_EQ(b->status, 7);
  EXPECT_EQ(b->describe(), "exit status 7");
}

TEST_F(ChildProcessTest, StopTerminatesAndKillsWhenIgnored) {
  ChildProcess polite({"/bin/sleep", "60"});
  const ChildExit e = polite.stop(milliseconds(5000));
  EXPECT_FALSE(e.exited);
  EXPECT_EQ(e.signal, SIGTERM);

  // exec keeps the ignored SIGTERM and leaves no grandchild holding stdout.
  ChildProcess stubborn({"/bin/sh", "-c", "trap '' TERM; exec sleep 60"});
  ASSERT_FALSE(stubborn.wait_for(milliseconds(200)));  // let it install the trap
  const ChildExit k = stubborn.stop(milliseconds(300));
  EXPECT_EQ(k.signal, SIGKILL);
  EXPECT_FALSE(stubborn.running());
}

TEST_F(ChildProcessTest, LogsAndEnvironmentReachTheChild) {
  const std::string log = path("child.log");
  ChildProcess c({"/bin/sh", "-c", "echo out $GP_TEST_VALUE; echo err >&2"},
                 {{"GP_TEST_VALUE=42"}, log});
  ASSERT_TRUE(c.wait_for(milliseconds(10000)));
  std::ifstream in(log);
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_NE(s.str().find("out 42"), std::string::npos) << s.str();
  EXPECT_NE(s.str().find("err"), std::string::npos) << s.str();
}

TEST_F(ChildProcessTest, DestructorLeavesNoProcessBehind) {
  pid_t pid;
  {
    ChildProcess c({"/bin/sleep", "60"});
    pid = c.pid();
    EXPECT_TRUE(c.running());
  }
  EXPECT_EQ(::kill(pid, 0), -1);  // gone and reaped
}

TEST_F(ChildProcessTest, AMissingProgramIsAnError) {
  EXPECT_THROW(ChildProcess({"/no/such/program"}), std::runtime_error);
}

}  // namespace
}  // namespace gp
