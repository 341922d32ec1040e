/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sick_lms_driver/arrival_clock.h"

#include <algorithm>

namespace sick_lms_driver
{
namespace
{
ArrivalClock::Clock::duration toDuration(double s)
{
  return std::chrono::duration_cast<ArrivalClock::Clock::duration>(std::chrono::duration<double>(s));
}
}  // namespace

ArrivalClock::ArrivalClock(double byte_seconds) : marks_(kMarks), byte_seconds_(byte_seconds) {}

uint64_t ArrivalClock::addChunk(std::size_t size, Clock::time_point read)
{
  ChunkMark& mark = marks_[next_];
  mark.start = received_;
  mark.size = size;
  mark.read = read;
  mark.prev = prev_read_;
  next_ = (next_ + 1) % kMarks;
  count_ = std::min(count_ + 1, kMarks);
  prev_read_ = read;
  received_ += size;
  return mark.start;
}

ArrivalClock::Clock::time_point ArrivalClock::arrivalOf(uint64_t offset) const
{
  const ChunkMark* oldest = nullptr;
  for (std::size_t i = 0; i < count_; ++i)
  {
    const ChunkMark& m = marks_[(next_ + kMarks - 1 - i) % kMarks];
    oldest = &m;
    if (offset >= m.start && offset < m.start + m.size)
    {
      const double back = static_cast<double>(m.start + m.size - 1 - offset) * byte_seconds_ / line_rate_;
      return std::max(m.read - toDuration(back), m.prev);
    }
  }
  if (oldest == nullptr)
    return Clock::now();
  const double back = static_cast<double>(oldest->start + oldest->size - 1 - offset) * byte_seconds_ / line_rate_;
  return oldest->read - toDuration(back);
}

}  // namespace sick_lms_driver
