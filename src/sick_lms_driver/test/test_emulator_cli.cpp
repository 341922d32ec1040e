// The lms2xx_emulator executable in standalone mode (no ROS master): command
// line, link life cycle, fault flags, signals.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "sick_lms_driver/commands.h"
#include "sick_lms_driver/replies.h"
#include "sick_lms_driver/telegram.h"

using namespace sick_lms_driver;

namespace
{

double now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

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

int waitExit(pid_t pid, double timeout)
{
  const double end = now() + timeout;
  int status = 0;
  while (now() < end)
  {
    if (waitpid(pid, &status, WNOHANG) == pid)
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

bool waitForLink(const std::string& path, double timeout)
{
  const double end = now() + timeout;
  while (now() < end)
  {
    if (access(path.c_str(), F_OK) == 0)
      return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

int openRaw(const std::string& path, speed_t speed)
{
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd < 0)
    return -1;
  termios t{};
  tcgetattr(fd, &t);
  cfmakeraw(&t);
  cfsetispeed(&t, speed);
  cfsetospeed(&t, speed);
  tcsetattr(fd, TCSANOW, &t);
  return fd;
}

/// Sends \p f and returns the first telegram with \p code within \p timeout (empty if none).
std::vector<uint8_t> ask(int fd, const Frame& f, uint8_t code, double timeout, TelegramDecoder* dec)
{
  dec->setRequestPending(true);
  if (::write(fd, f.data(), f.size) != static_cast<ssize_t>(f.size))
    return {};
  std::vector<uint8_t> found;
  const double end = now() + timeout;
  uint8_t buf[2048];
  while (found.empty() && now() < end)
  {
    pollfd p{ fd, POLLIN, 0 };
    if (::poll(&p, 1, 20) <= 0)
      continue;
    const ssize_t n = ::read(fd, buf, sizeof(buf));
    if (n <= 0)
      continue;
    dec->feedAll(buf, static_cast<std::size_t>(n), [&](DecodeEvent ev, const TelegramView& t) {
      if (found.empty() && ev == DecodeEvent::kTelegram && t.command() == code)
        found.assign(t.bytes(), t.bytes() + t.size());
    });
  }
  return found;
}

std::string link(const char* name) { return "/tmp/lms2xx_cli_test_" + std::to_string(getpid()) + "_" + name; }

}  // namespace

TEST(EmulatorCli, RunsWithoutMasterAndRemovesLinkOnSignal)
{
  const std::string path = link("basic");
  // A stale link from an earlier run is replaced.
  ASSERT_EQ(symlink("/nonexistent/pts", path.c_str()), 0);
  const pid_t pid = spawn({ "--link", path, "--baud", "38400", "--type", "LMS291;S05;V09.99 " });
  ASSERT_GT(pid, 0);
  const double end = now() + 5.0;
  char target[256] = {};
  while (now() < end)
  {
    const ssize_t n = readlink(path.c_str(), target, sizeof(target) - 1);
    if (n > 0 && std::string(target, n).rfind("/dev/pts/", 0) == 0)
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(std::string(target).rfind("/dev/pts/", 0), 0u) << target;
  const int fd = openRaw(path, B38400);
  ASSERT_GE(fd, 0);
  TelegramDecoder dec(DecoderRole::kHost);
  const auto ba = ask(fd, makeTypeRequest(), kReplyType, 1.0, &dec);
  ASSERT_FALSE(ba.empty());
  std::string type;
  ASSERT_TRUE(decodeTypeString(TelegramView(ba.data(), ba.size(), true), &type));
  EXPECT_EQ(type, "LMS291;S05;V09.99 ");
  const auto b1 = ask(fd, makeStatusRequest(), kReplyStatus, 1.0, &dec);
  StatusReply st;
  ASSERT_TRUE(decodeStatus(TelegramView(b1.data(), b1.size(), true), &st));
  EXPECT_EQ(st.baud, 38400u);
  ::close(fd);
  kill(pid, SIGTERM);
  EXPECT_EQ(waitExit(pid, 3.0), 0);
  EXPECT_NE(access(path.c_str(), F_OK), 0);
  struct stat sb;
  EXPECT_NE(lstat(path.c_str(), &sb), 0) << "link left behind";
}

TEST(EmulatorCli, BadArgumentsExitWithUsage)
{
  EXPECT_EQ(waitExit(spawn({ "--bogus" }), 3.0), 2);
  EXPECT_EQ(waitExit(spawn({}), 3.0), 2);  // no --link
  EXPECT_EQ(waitExit(spawn({ "--link", link("x"), "--drop-bytes", "2" }), 3.0), 2);
  EXPECT_EQ(waitExit(spawn({ "--link", link("y"), "--baud", "12345" }), 3.0), 1);
  EXPECT_EQ(waitExit(spawn({ "--link", link("z"), "--seed" }), 3.0), 2);
}

TEST(EmulatorCli, UnplugAtReLinksAndCorruptEveryCounts)
{
  const std::string path = link("unplug");
  const pid_t pid = spawn({ "--link", path, "--baud", "500000", "--unplug-at", "0.8", "--unplug-for", "0.5",
                            "--corrupt-every", "2" });
  ASSERT_TRUE(waitForLink(path, 5.0));
  int fd = openRaw(path, B500000);
  ASSERT_GE(fd, 0);
  TelegramDecoder dec(DecoderRole::kHost);
  ASSERT_FALSE(ask(fd, makeVariant(180, 100), kReplyVariant, 1.0, &dec).empty());
  // Stream until the unplug: every second telegram has a bad CRC.
  ASSERT_FALSE(ask(fd, makeStartContinuous(), kReplySwitchMode, 1.0, &dec).empty());
  bool hung_up = false;
  uint64_t scans = 0;
  uint8_t buf[4096];
  const double end = now() + 3.0;
  while (!hung_up && now() < end)
  {
    pollfd p{ fd, POLLIN, 0 };
    if (::poll(&p, 1, 20) <= 0)
      continue;
    if (p.revents & (POLLHUP | POLLERR))
    {
      hung_up = true;
      break;
    }
    const ssize_t n = ::read(fd, buf, sizeof(buf));
    if (n <= 0)
    {
      hung_up = n == 0 || errno != EAGAIN;
      continue;
    }
    dec.feedAll(buf, static_cast<std::size_t>(n), [&](DecodeEvent ev, const TelegramView& t) {
      if (ev == DecodeEvent::kTelegram && t.command() == kReplyValues)
        ++scans;
    });
  }
  EXPECT_TRUE(hung_up);
  EXPECT_GT(scans, 5u);
  EXPECT_NEAR(static_cast<double>(dec.stats().crc_errors), static_cast<double>(scans), scans * 0.3 + 2);
  ::close(fd);
  // Link removed during the unplug, back afterwards; the unit still streams at 500k.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_NE(access(path.c_str(), F_OK), 0);
  ASSERT_TRUE(waitForLink(path, 2.0));
  fd = openRaw(path, B500000);
  ASSERT_GE(fd, 0);
  TelegramDecoder dec2(DecoderRole::kHost);
  ASSERT_FALSE(ask(fd, makeStopContinuous(), kReplySwitchMode, 1.0, &dec2).empty());
  ::close(fd);
  kill(pid, SIGINT);
  EXPECT_EQ(waitExit(pid, 3.0), 0);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
