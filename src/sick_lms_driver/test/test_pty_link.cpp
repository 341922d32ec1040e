/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * PtyLink on a real pseudo-terminal: the symlinked slave is a tty, bytes cross
 * both ways unchanged (both ends raw, no echo), the host's rate is read back
 * from the master, the line outlives a host's close and reopen, close() is an
 * unplug, create() refuses a regular file and reports a path it cannot link.
 */
#include "sick_lms_driver/pty_link.h"

#include <gtest/gtest.h>

#include <dirent.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "test_util.h"

using sick_lms_driver::PtyLink;
namespace test = sick_lms_driver::test;

namespace
{
/// Every byte value once, 0x00..0xFF.
std::vector<uint8_t> allBytes()
{
  std::vector<uint8_t> v(256);
  for (int i = 0; i < 256; ++i)
    v[i] = static_cast<uint8_t>(i);
  return v;
}

/// Where @p path points ("" if it is no symlink).
std::string linkTarget(const std::string& path)
{
  char buf[256] = {};
  const ssize_t n = ::readlink(path.c_str(), buf, sizeof(buf) - 1);
  return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
}

/// True if something (even a dangling symlink) is at @p path.
bool entryExists(const std::string& path)
{
  struct stat st
  {
  };
  return ::lstat(path.c_str(), &st) == 0;
}

/// Open file descriptors of this process.
int openFdCount()
{
  int n = 0;
  DIR* d = ::opendir("/proc/self/fd");
  if (d == nullptr)
    return -1;
  while (const dirent* e = ::readdir(d))
    n += e->d_name[0] != '.' ? 1 : 0;
  ::closedir(d);
  return n - 1;  // the directory stream's own fd
}

/// The host's output speed code on @p fd (0 when tcgetattr fails).
speed_t hostSpeed(int fd)
{
  termios t{};
  return tcgetattr(fd, &t) == 0 ? cfgetospeed(&t) : 0;
}

/// What @p link delivers from the host until @p want bytes came or @p timeout_s [s] passed.
std::vector<uint8_t> readLink(PtyLink& link, std::size_t want, double timeout_s)
{
  std::vector<uint8_t> out;
  test::waitFor(
      [&]
      {
        uint8_t b[512];
        const std::size_t n = link.read(b, sizeof(b));
        out.insert(out.end(), b, b + n);
        return out.size() >= want;
      },
      timeout_s, 0.002);
  return out;
}

/// The host's end: the link path opened like a serial port, termios left as found.
class Host
{
public:
  ~Host() { close(); }
  bool open(const std::string& path)
  {
    close();
    fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    return fd_ >= 0;
  }
  void close()
  {
    if (fd_ >= 0)
      ::close(fd_);
    fd_ = -1;
  }
  int fd() const { return fd_; }

private:
  int fd_ = -1;
};

class PtyLinkTest : public ::testing::Test
{
protected:
  void TearDown() override { ::unlink(path_.c_str()); }

  const std::string path_ = test::uniquePath(::testing::UnitTest::GetInstance()->current_test_info()->name());
};

TEST_F(PtyLinkTest, CreateLinksTheSlaveTtyAtThePath)
{
  PtyLink link(path_);
  EXPECT_FALSE(link.isOpen());
  EXPECT_EQ(link.fd(), -1);
  EXPECT_EQ(link.slaveName(), "");
  std::string error;
  ASSERT_TRUE(link.create(&error)) << error;
  EXPECT_EQ(error, "");
  EXPECT_TRUE(link.isOpen());
  EXPECT_GE(link.fd(), 0);
  EXPECT_EQ(link.linkPath(), path_);
  const std::string slave = link.slaveName();
  EXPECT_EQ(slave.rfind("/dev/pts/", 0), 0u) << slave;
  EXPECT_EQ(linkTarget(path_), slave);
  struct stat st
  {
  };
  ASSERT_EQ(::stat(slave.c_str(), &st), 0) << std::strerror(errno);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  Host host;
  ASSERT_TRUE(host.open(path_)) << std::strerror(errno);
  EXPECT_EQ(::isatty(host.fd()), 1);
  EXPECT_EQ(::isatty(link.fd()), 1);  // the master is a tty too
}

TEST_F(PtyLinkTest, EveryByteCrossesBothWaysUnchangedWithoutEcho)
{
  PtyLink link(path_);
  ASSERT_TRUE(link.create(nullptr));
  Host host;
  ASSERT_TRUE(host.open(path_));  // no termios set: the line must already be raw
  const std::vector<uint8_t> all = allBytes();
  // Nothing pending: read returns at once with nothing.
  uint8_t b[16];
  const test::Steady::time_point t0 = test::Steady::now();
  EXPECT_EQ(link.read(b, sizeof(b)), 0u);
  EXPECT_LT(test::secondsSince(t0), 0.05);
  // Host -> emulator: CR, ^C, ^D, DEL and XON/XOFF arrive as they were sent.
  ASSERT_EQ(::write(host.fd(), all.data(), all.size()), 256);
  EXPECT_EQ(readLink(link, all.size(), 1.0), all);
  // Emulator -> host.
  EXPECT_EQ(link.write(all.data(), all.size()), all.size());
  EXPECT_EQ(test::readFd(host.fd(), all.size(), 1.0), all);
  // No echo of either direction back to its sender.
  EXPECT_TRUE(readLink(link, 1, 0.1).empty());
  EXPECT_TRUE(test::readFd(host.fd(), 1, 0.1).empty());
}

TEST_F(PtyLinkTest, HostBaudIsTheRateTheHostSet)
{
  PtyLink link(path_);
  EXPECT_EQ(link.hostBaud(), 0u);  // no line yet
  ASSERT_TRUE(link.create(nullptr));
  EXPECT_EQ(link.hostBaud(), 9600u);  // a powered-on LMS talks at 9600
  Host host;
  ASSERT_TRUE(host.open(path_));
  EXPECT_EQ(hostSpeed(host.fd()), static_cast<speed_t>(B9600));
  for (int baud : { 19200, 38400, 500000, 9600 })
  {
    ASSERT_TRUE(test::setRaw(host.fd(), baud));
    EXPECT_EQ(link.hostBaud(), static_cast<uint32_t>(baud));
  }
  // A rate an LMS does not have reads back as unknown.
  termios t{};
  ASSERT_EQ(tcgetattr(host.fd(), &t), 0);
  cfsetispeed(&t, B115200);
  cfsetospeed(&t, B115200);
  ASSERT_EQ(tcsetattr(host.fd(), TCSANOW, &t), 0);
  EXPECT_EQ(link.hostBaud(), 0u);
  link.close(true);
  EXPECT_EQ(link.hostBaud(), 0u);
}

TEST_F(PtyLinkTest, LineAndRateOutliveTheHostClosingAndReopening)
{
  PtyLink link(path_);
  ASSERT_TRUE(link.create(nullptr));
  Host host;
  ASSERT_TRUE(host.open(path_));
  ASSERT_TRUE(test::setRaw(host.fd(), 38400));
  host.close();
  // No hang-up on the master while the host is away (the link holds a slave fd).
  pollfd p{ link.fd(), POLLIN, 0 };
  EXPECT_EQ(::poll(&p, 1, 50), 0) << "revents " << p.revents;
  EXPECT_EQ(link.hostBaud(), 38400u);
  // Reopened without touching termios: still 38400 and raw.
  ASSERT_TRUE(host.open(path_));
  EXPECT_EQ(hostSpeed(host.fd()), static_cast<speed_t>(B38400));
  const std::vector<uint8_t> msg = { 0x02, 0x80, 0x0D, 0x03, 0x00 };
  EXPECT_EQ(link.write(msg.data(), msg.size()), msg.size());
  EXPECT_EQ(test::readFd(host.fd(), msg.size(), 1.0), msg);
  ASSERT_EQ(::write(host.fd(), msg.data(), msg.size()), static_cast<ssize_t>(msg.size()));
  EXPECT_EQ(readLink(link, msg.size(), 1.0), msg);
}

TEST_F(PtyLinkTest, CloseIsAnUnplugAndCreateLinksANewLine)
{
  PtyLink link(path_);
  ASSERT_TRUE(link.create(nullptr));
  const std::string first = link.slaveName();
  Host host;
  ASSERT_TRUE(host.open(path_));
  link.close(false);
  EXPECT_FALSE(link.isOpen());
  EXPECT_EQ(link.fd(), -1);
  EXPECT_EQ(link.slaveName(), "");
  uint8_t b[4] = { 1, 2, 3, 4 };
  EXPECT_EQ(link.read(b, sizeof(b)), 0u);
  EXPECT_EQ(link.write(b, sizeof(b)), 0u);
  // The host sees a hang-up, then end of file or EIO (not EAGAIN: the line is gone, not idle).
  pollfd p{ host.fd(), POLLIN, 0 };
  ASSERT_EQ(::poll(&p, 1, 500), 1);
  EXPECT_NE(p.revents & POLLHUP, 0) << "revents " << p.revents;
  errno = 0;
  const ssize_t r = ::read(host.fd(), b, sizeof(b));
  EXPECT_TRUE(r == 0 || (r == -1 && errno == EIO)) << "read " << r << ": " << std::strerror(errno);
  host.close();
  // close(false) left the link, pointing at a slave that is gone.
  EXPECT_TRUE(entryExists(path_));
  EXPECT_EQ(linkTarget(path_), first);
  EXPECT_FALSE(host.open(path_));

  // Created again: the stale link is replaced and the new line works.
  std::string error;
  ASSERT_TRUE(link.create(&error)) << error;
  EXPECT_EQ(linkTarget(path_), link.slaveName());
  ASSERT_TRUE(host.open(path_)) << std::strerror(errno);
  const std::vector<uint8_t> msg = { 0x06 };
  EXPECT_EQ(link.write(msg.data(), msg.size()), 1u);
  EXPECT_EQ(test::readFd(host.fd(), 1, 1.0), msg);
  host.close();
  link.close(true);
  EXPECT_FALSE(entryExists(path_)) << "close(true) left the link";
}

TEST_F(PtyLinkTest, DestructorRemovesTheLinkAndAStaleLinkIsReplaced)
{
  ASSERT_EQ(::symlink("/nonexistent/pts/99", path_.c_str()), 0);
  {
    PtyLink link(path_);
    ASSERT_TRUE(link.create(nullptr));
    EXPECT_EQ(linkTarget(path_), link.slaveName());
  }
  EXPECT_FALSE(entryExists(path_));
}

TEST_F(PtyLinkTest, RefusesARegularFileAndLeavesIt)
{
  {
    std::ofstream f(path_);
    f << "not a tty\n";
  }
  const int fds = openFdCount();
  {
    PtyLink link(path_);
    std::string error;
    EXPECT_FALSE(link.create(&error));
    EXPECT_EQ(error, path_ + " exists and is not a symlink");
    EXPECT_FALSE(link.isOpen());
    EXPECT_EQ(link.slaveName(), "");
    EXPECT_FALSE(link.create(nullptr));  // no reason wanted: still refused
    EXPECT_EQ(openFdCount(), fds) << "a failed create() leaked the pty";
  }
  // Neither the failed create() nor the destructor removed the file.
  std::ifstream f(path_);
  std::string line;
  ASSERT_TRUE(std::getline(f, line));
  EXPECT_EQ(line, "not a tty");
}

TEST_F(PtyLinkTest, ReportsAPathItCannotLink)
{
  const std::string bad = "/nonexistent_dir_" + std::to_string(getpid()) + "/lms";
  const int fds = openFdCount();
  PtyLink link(bad);
  std::string error;
  EXPECT_FALSE(link.create(&error));
  EXPECT_EQ(error, "symlink " + bad + ": " + std::strerror(ENOENT));
  EXPECT_FALSE(link.isOpen());
  EXPECT_EQ(link.fd(), -1);
  EXPECT_EQ(link.hostBaud(), 0u);
  EXPECT_EQ(openFdCount(), fds) << "a failed create() leaked the pty";
}

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
