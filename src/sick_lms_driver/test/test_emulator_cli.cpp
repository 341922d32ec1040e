/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * The lms2xx_emulator executable in standalone mode (no ROS master): command
 * line, link life cycle, fault flags, signals.
 */
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <cmath>
#include <string>
#include <vector>

#include "sick_lms_driver/commands.h"
#include "sick_lms_driver/replies.h"
#include "sick_lms_driver/telegram.h"
#include "test_util.h"

using namespace sick_lms_driver;

namespace
{

using test::HostClient;

pid_t spawn(const std::vector<std::string>& args)
{
  const pid_t pid = fork();
  if (pid == 0)
  {
    std::vector<char*> argv;
    std::string exe = LMS2XX_EMULATOR;
    argv.push_back(&exe[0]);
    std::vector<std::string> copy = args;
    for (auto& a : copy)
      argv.push_back(&a[0]);
    argv.push_back(nullptr);
    // Keep the master URI unreachable: standalone mode must not need one.
    setenv("ROS_MASTER_URI", "http://127.0.0.1:1", 1);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

std::string link(const char* name) { return test::uniquePath(std::string("cli_") + name); }

}  // namespace

TEST(EmulatorCli, RunsWithoutMasterAndRemovesLinkOnSignal)
{
  const std::string path = link("basic");
  // A stale link from an earlier run is replaced.
  ASSERT_EQ(symlink("/nonexistent/pts", path.c_str()), 0);
  const pid_t pid = spawn({ "--link", path, "--baud", "38400", "--type", "LMS291;S05;V09.99 " });
  ASSERT_GT(pid, 0);
  char target[256] = {};
  test::waitFor(
      [&]
      {
        const ssize_t n = readlink(path.c_str(), target, sizeof(target) - 1);
        return n > 0 && std::string(target, n).rfind("/dev/pts/", 0) == 0;
      },
      5.0, 0.01);
  ASSERT_EQ(std::string(target).rfind("/dev/pts/", 0), 0u) << target;
  HostClient host;
  ASSERT_TRUE(host.open(path, 38400));
  const auto ba = host.ask(makeTypeRequest(), kReplyType);
  ASSERT_FALSE(ba.empty());
  std::string type;
  ASSERT_TRUE(decodeTypeString(TelegramView(ba.data(), ba.size(), true), &type));
  EXPECT_EQ(type, "LMS291;S05;V09.99 ");
  const auto b1 = host.ask(makeStatusRequest(), kReplyStatus);
  StatusReply st;
  ASSERT_TRUE(decodeStatus(TelegramView(b1.data(), b1.size(), true), &st));
  EXPECT_EQ(st.baud, 38400u);
  host.close();
  kill(pid, SIGTERM);
  EXPECT_EQ(test::waitExit(pid, 3.0), 0);
  EXPECT_NE(access(path.c_str(), F_OK), 0);
  struct stat sb;
  EXPECT_NE(lstat(path.c_str(), &sb), 0) << "link left behind";
}

TEST(EmulatorCli, BadArgumentsExitWithUsage)
{
  EXPECT_EQ(test::waitExit(spawn({ "--bogus" }), 3.0), 2);
  EXPECT_EQ(test::waitExit(spawn({}), 3.0), 2);  // no --link
  EXPECT_EQ(test::waitExit(spawn({ "--link", link("x"), "--drop-bytes", "2" }), 3.0), 2);
  EXPECT_EQ(test::waitExit(spawn({ "--link", link("y"), "--baud", "12345" }), 3.0), 1);
  EXPECT_EQ(test::waitExit(spawn({ "--link", link("z"), "--seed" }), 3.0), 2);
}

TEST(EmulatorCli, UnplugAtReLinksAndCorruptEveryCounts)
{
  const std::string path = link("unplug");
  const pid_t pid = spawn(
      { "--link", path, "--baud", "500000", "--unplug-at", "0.8", "--unplug-for", "0.5", "--corrupt-every", "2" });
  ASSERT_TRUE(test::waitForPath(path, true, 5.0));
  HostClient host;
  ASSERT_TRUE(host.open(path, 500000));
  ASSERT_FALSE(host.ask(makeVariant(180, 100), kReplyVariant).empty());
  // Stream until the unplug: every second telegram has a bad CRC.
  ASSERT_FALSE(host.ask(makeStartContinuous(), kReplySwitchMode).empty());
  uint64_t scans = 0;
  const bool line_ok = host.readFor(3.0,
                                    [&scans](const test::Event& e)
                                    {
                                      scans += (e.type == DecodeEvent::kTelegram && e.code() == kReplyValues) ? 1 : 0;
                                      return false;
                                    });
  EXPECT_FALSE(line_ok) << "no hang-up within 3 s";
  EXPECT_GT(scans, 5u);
  EXPECT_NEAR(static_cast<double>(host.stats().crc_errors), static_cast<double>(scans), scans * 0.3 + 2);
  host.close();
  // Link removed during the unplug, back afterwards; the unit still streams at 500k.
  EXPECT_TRUE(test::waitForPath(path, false, 0.5));
  ASSERT_TRUE(test::waitForPath(path, true, 2.0));
  HostClient again;
  ASSERT_TRUE(again.open(path, 500000));
  ASSERT_FALSE(again.ask(makeStopContinuous(), kReplySwitchMode).empty());
  again.close();
  kill(pid, SIGINT);
  EXPECT_EQ(test::waitExit(pid, 3.0), 0);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
