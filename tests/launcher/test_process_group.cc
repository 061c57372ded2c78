// Child supervision with real processes (/bin/sh, /bin/sleep): exits, signals, stop-all, logs,
// and that nothing survives the ProcessGroup.
#include "swarmcare/launcher/process_group.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>
#include <sstream>

namespace swarmcare::launcher {
namespace {

using namespace std::chrono_literals;

// A process counts as alive unless it is gone or a zombie (an orphan's zombie waits for init).
char State(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return 0;
  const auto close = line.rfind(')');
  return close == std::string::npos || close + 2 >= line.size() ? 0 : line[close + 2];
}
bool Alive(pid_t pid) { const char s = State(pid); return s != 0 && s != 'Z'; }

// Any live process left in process group `pgid`?
bool GroupAlive(pid_t pgid) {
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    const auto close = line.rfind(')');
    std::istringstream rest(line.substr(close + 2));
    char state;
    long ppid, pgrp;
    rest >> state >> ppid >> pgrp;
    if (pgrp == pgid && state != 'Z') return true;
  }
  return false;
}

TEST(ProcessGroup, ReportsExitCodesAndSignals) {
  ProcessGroup g;
  const pid_t ok = g.Start({"ok", {"/bin/sh", "-c", "exit 0"}, {}, ""});
  auto e = g.Wait(ok, 5s);
  ASSERT_TRUE(e);
  EXPECT_FALSE(e->signaled);
  EXPECT_EQ(e->exit_code, 0);
  const pid_t fails = g.Start({"fails", {"/bin/sh", "-c", "exit 3"}, {}, ""});
  e = g.Wait(fails, 5s);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->exit_code, 3);
  EXPECT_EQ(e->name, "fails");
  const pid_t sleeper = g.Start({"sleeper", {"/bin/sleep", "30"}, {}, ""});
  g.Signal(sleeper, SIGKILL);
  e = g.Wait(sleeper, 5s);
  ASSERT_TRUE(e);
  EXPECT_TRUE(e->signaled);
  EXPECT_EQ(e->signal, SIGKILL);
  EXPECT_EQ(e->Describe(), "killed by signal 9 (Killed)");
}

TEST(ProcessGroup, StopAllEndsEveryChildAlsoStoppedOnesAndGrandchildren) {
  ProcessGroup g;
  const pid_t a = g.Start({"a", {"/bin/sleep", "30"}, {}, ""});
  const pid_t b = g.Start({"b", {"/bin/sh", "-c", "sleep 30 & sleep 30"}, {}, ""});
  const pid_t c = g.Start({"c", {"/bin/sh", "-c", "trap '' TERM; sleep 30"}, {}, ""});  // ignores TERM
  g.Signal(a, SIGSTOP);
  std::this_thread::sleep_for(100ms);
  const auto exits = g.StopAll(500ms);
  EXPECT_EQ(exits.size(), 3u);
  EXPECT_EQ(g.running_count(), 0u);
  std::this_thread::sleep_for(50ms);
  EXPECT_FALSE(Alive(a));
  EXPECT_FALSE(Alive(b));
  EXPECT_FALSE(Alive(c));
  EXPECT_FALSE(GroupAlive(b));  // b's process group (its background sleep) is gone too
}

TEST(ProcessGroup, DestructorStopsWhatStillRuns) {
  pid_t pid = 0;
  {
    ProcessGroup g;
    pid = g.Start({"sleeper", {"/bin/sleep", "30"}, {}, ""});
    EXPECT_TRUE(Alive(pid));
  }
  EXPECT_FALSE(Alive(pid));
}

TEST(ProcessGroup, WritesTheChildsOutputAndEnvironmentToItsLog) {
  const std::string log = testing::TempDir() + "/process_group_log.txt";
  ProcessGroup g;
  const pid_t p = g.Start({"echo", {"/bin/sh", "-c", "echo out $SWARMCARE_TEST_VAR; echo err >&2"},
                           {{"SWARMCARE_TEST_VAR", "42"}}, log});
  ASSERT_TRUE(g.Wait(p, 5s));
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("out 42"), std::string::npos);
  EXPECT_NE(text.str().find("err"), std::string::npos);
}

TEST(ProcessGroup, AMissingExecutableIsAClearError) {
  ProcessGroup g;
  try {
    g.Start({"ghost", {"/nonexistent/ghost"}, {}, ""});
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot start ghost"), std::string::npos) << e.what();
  }
  EXPECT_EQ(g.running_count(), 0u);
}

}  // namespace
}  // namespace swarmcare::launcher
