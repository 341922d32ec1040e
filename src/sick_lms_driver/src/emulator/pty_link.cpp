/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sick_lms_driver/pty_link.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "sick_lms_driver/line_speed.h"

namespace sick_lms_driver
{
PtyLink::PtyLink(std::string link_path) : link_(std::move(link_path)) {}

PtyLink::~PtyLink() { close(true); }

bool PtyLink::create(std::string* error)
{
  const int m = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (m < 0 || grantpt(m) != 0 || unlockpt(m) != 0)
  {
    if (error)
      *error = std::string("posix_openpt: ") + std::strerror(errno);
    if (m >= 0)
      ::close(m);
    return false;
  }
  const char* name = ptsname(m);
  const std::string sname = name ? name : "";
  const int s = ::open(sname.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (s < 0)
  {
    if (error)
      *error = "open " + sname + ": " + std::strerror(errno);
    ::close(m);
    return false;
  }
  termios t{};
  tcgetattr(s, &t);
  cfmakeraw(&t);
  cfsetispeed(&t, speedCodeOfBaud(9600));
  cfsetospeed(&t, speedCodeOfBaud(9600));
  tcsetattr(s, TCSANOW, &t);
  struct stat st
  {
  };
  if (::lstat(link_.c_str(), &st) == 0)
  {
    if (!S_ISLNK(st.st_mode))
    {
      if (error)
        *error = link_ + " exists and is not a symlink";
      ::close(s);
      ::close(m);
      return false;
    }
    ::unlink(link_.c_str());
  }
  if (::symlink(sname.c_str(), link_.c_str()) != 0)
  {
    if (error)
      *error = "symlink " + link_ + ": " + std::strerror(errno);
    ::close(s);
    ::close(m);
    return false;
  }
  master_ = m;
  slave_ = s;
  std::lock_guard<std::mutex> lock(name_mutex_);
  slave_name_ = sname;
  return true;
}

void PtyLink::close(bool remove_link)
{
  if (master_ >= 0)
    ::close(master_);
  if (slave_ >= 0)
    ::close(slave_);
  master_ = slave_ = -1;
  if (remove_link)
  {
    struct stat st
    {
    };
    if (::lstat(link_.c_str(), &st) == 0 && S_ISLNK(st.st_mode))
      ::unlink(link_.c_str());
  }
  std::lock_guard<std::mutex> lock(name_mutex_);
  slave_name_.clear();
}

std::size_t PtyLink::read(uint8_t* buf, std::size_t max)
{
  if (master_ < 0)
    return 0;
  const ssize_t r = ::read(master_, buf, max);
  return r > 0 ? static_cast<std::size_t>(r) : 0;
}

std::size_t PtyLink::write(const uint8_t* bytes, std::size_t n)
{
  if (master_ < 0)
    return 0;
  const ssize_t w = ::write(master_, bytes, n);
  return w > 0 ? static_cast<std::size_t>(w) : 0;
}

uint32_t PtyLink::hostBaud() const
{
  termios t{};
  if (master_ < 0 || tcgetattr(master_, &t) != 0)
    return 0;
  return static_cast<uint32_t>(baudOfSpeedCode(cfgetospeed(&t)));
}

std::string PtyLink::slaveName() const
{
  std::lock_guard<std::mutex> lock(name_mutex_);
  return slave_name_;
}

}  // namespace sick_lms_driver
