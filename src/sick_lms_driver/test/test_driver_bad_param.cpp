/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * rostest: lms_driver_node given a bad parameter exits with status 2 at start-up with
 * exactly one line of output, "<node>: parameter ~<name>: <problem>" at FATAL level.
 * The deprecated names ~port and ~baud still work (against the emulator), with one
 * WARN line naming the new name; given both, the new name wins.
 */
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <sstream>
#include <string>
#include <vector>

#include "sick_lms_driver/emulator.h"
#include "test_util.h"

namespace
{
using sick_lms_driver::test::CommandResult;

std::string joined(const CommandResult& r)
{
  std::ostringstream s;
  for (const auto& l : r.lines)
    s << "  | " << l << "\n";
  return s.str();
}

std::string g_last_name;

CommandResult runNodeNamed(const std::string& args)
{
  // ROS_MASTER_URI comes from rostest; a unique name keeps runs apart.
  static int n = 0;
  g_last_name = "bad_param_" + std::to_string(n++);
  return sick_lms_driver::test::runCommand(std::string(LMS_DRIVER_NODE) + " __name:=" + g_last_name + " " + args);
}

/// The node exits 2 with one FATAL line "<node>: parameter ~<param>: <problem>".
void expectOneLineNaming(const std::string& args, const std::string& param)
{
  CommandResult r = runNodeNamed(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << joined(r);
  ASSERT_EQ(r.lines.size(), 1u) << args << "\n" << joined(r);
  EXPECT_NE(r.lines[0].find("[FATAL]"), std::string::npos) << r.lines[0];
  EXPECT_NE(r.lines[0].find(g_last_name + ": parameter ~" + param + ": "), std::string::npos) << r.lines[0];
}

TEST(BadParameter, BaudNotAnLmsRate)
{
  expectOneLineNaming("_serial_baud:=57600 _serial_port:=/dev/null", "serial_baud");
  CommandResult r = runNodeNamed("_serial_baud:=1234");
  ASSERT_EQ(r.lines.size(), 1u) << joined(r);
  EXPECT_NE(r.lines[0].find("parameter ~serial_baud: must be one of 9600|19200|38400|500000, got 1234"),
            std::string::npos)
      << r.lines[0];
}

TEST(BadParameter, BaudOfWrongType) { expectOneLineNaming("_serial_baud:=fast", "serial_baud"); }

TEST(BadParameter, EmptyPort) { expectOneLineNaming("_serial_port:=''", "serial_port"); }

TEST(BadParameter, Angle) { expectOneLineNaming("_angle:=90", "angle"); }

TEST(BadParameter, Resolution) { expectOneLineNaming("_resolution:=0.3", "resolution"); }

TEST(BadParameter, Units) { expectOneLineNaming("_units:=inch", "units"); }

TEST(BadParameter, Address) { expectOneLineNaming("_address:=300", "address"); }

TEST(BadParameter, TimeOffsetNotANumber)
{
  expectOneLineNaming("_time_offset:=soon", "time_offset");
  expectOneLineNaming("_time_offset:=-2.5", "time_offset");
}

TEST(BadParameter, DeprecatedNameWithABadValueIsNamedAsGiven)
{
  CommandResult r = runNodeNamed("_baud:=57600");
  EXPECT_EQ(r.exit_code, 2) << joined(r);
  ASSERT_EQ(r.lines.size(), 2u) << joined(r);
  EXPECT_NE(r.lines[0].find("[ WARN]"), std::string::npos) << r.lines[0];
  EXPECT_NE(r.lines[0].find("parameter ~baud is deprecated, use ~serial_baud"), std::string::npos) << r.lines[0];
  EXPECT_NE(r.lines[1].find(g_last_name + ": parameter ~baud: "), std::string::npos) << r.lines[1];
}

/// A node started in the background with its output on a pipe.
class NodeProcess
{
public:
  explicit NodeProcess(const std::string& args)
  {
    int fds[2];
    if (pipe(fds) != 0)
      return;
    name_ = "old_names_" + std::to_string(getpid());
    pid_ = fork();
    if (pid_ == 0)
    {
      dup2(fds[1], STDOUT_FILENO);
      dup2(fds[1], STDERR_FILENO);
      ::close(fds[0]);
      ::close(fds[1]);
      const std::string cmd = std::string("exec ") + LMS_DRIVER_NODE + " __name:=" + name_ + " " + args;
      execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    ::close(fds[1]);
    out_ = fds[0];
    fcntl(out_, F_SETFL, fcntl(out_, F_GETFL) | O_NONBLOCK);
  }
  ~NodeProcess()
  {
    if (pid_ > 0)
    {
      kill(pid_, SIGINT);
      sick_lms_driver::test::waitExit(pid_, 5.0, 0.02);
    }
    if (out_ >= 0)
      ::close(out_);
  }
  /// Output lines so far.
  const std::vector<std::string>& lines()
  {
    char buf[1024];
    ssize_t n;
    while ((n = ::read(out_, buf, sizeof(buf))) > 0)
      partial_.append(buf, static_cast<std::size_t>(n));
    std::size_t nl;
    while ((nl = partial_.find('\n')) != std::string::npos)
    {
      lines_.push_back(partial_.substr(0, nl));
      partial_.erase(0, nl + 1);
    }
    return lines_;
  }
  bool running() const { return pid_ > 0 && waitpid(pid_, nullptr, WNOHANG) == 0; }

private:
  pid_t pid_ = -1;
  int out_ = -1;
  std::string name_;
  std::string partial_;
  std::vector<std::string> lines_;
};

bool anyLineHas(const std::vector<std::string>& lines, const std::string& text)
{
  for (const auto& l : lines)
    if (l.find(text) != std::string::npos)
      return true;
  return false;
}

TEST(DeprecatedNames, PortAndBaudStillWorkAndWarn)
{
  sick_lms_driver::EmulatorOptions opt;
  opt.link = sick_lms_driver::test::uniquePath("old_names");
  sick_lms_driver::Lms2xxEmulator emu(opt);
  std::string err;
  ASSERT_TRUE(emu.start(&err)) << err;
  NodeProcess node("_port:=" + opt.link + " _baud:=19200");
  // The driver found the unit on the old ~port and switched it to the old ~baud.
  EXPECT_TRUE(sick_lms_driver::test::waitFor([&] { return emu.deviceBaud() == 19200u; }, 10.0))
      << "device at " << emu.deviceBaud() << " Bd";
  EXPECT_TRUE(sick_lms_driver::test::waitFor([&] { return emu.stats().scans_sent > 3; }, 5.0));
  EXPECT_TRUE(node.running());
  const std::vector<std::string>& lines = node.lines();
  EXPECT_TRUE(anyLineHas(lines, "parameter ~port is deprecated, use ~serial_port")) << lines.size() << " lines";
  EXPECT_TRUE(anyLineHas(lines, "parameter ~baud is deprecated, use ~serial_baud"));
  emu.stop();
}

TEST(DeprecatedNames, TheNewNameWinsAndTheWarningSaysSo)
{
  sick_lms_driver::EmulatorOptions opt;
  opt.link = sick_lms_driver::test::uniquePath("new_wins");
  sick_lms_driver::Lms2xxEmulator emu(opt);
  std::string err;
  ASSERT_TRUE(emu.start(&err)) << err;
  NodeProcess node("_port:=/nonexistent/ttyLMS _serial_port:=" + opt.link + " _baud:=9600 _serial_baud:=38400");
  EXPECT_TRUE(sick_lms_driver::test::waitFor([&] { return emu.deviceBaud() == 38400u; }, 10.0))
      << "device at " << emu.deviceBaud() << " Bd";
  const std::vector<std::string>& lines = node.lines();
  EXPECT_TRUE(anyLineHas(lines, "parameter ~port is deprecated and ignored: ~serial_port is set and wins"));
  EXPECT_TRUE(anyLineHas(lines, "parameter ~baud is deprecated and ignored: ~serial_baud is set and wins"));
  emu.stop();
}

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
