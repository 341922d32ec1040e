/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// libFuzzer harness: the emulator's request parser and device state machine
// (DeviceModel) on a virtual clock. The input is a script of records: framed
// requests (the harness adds STX/ADR/LEN/CRC so the parser sees them), raw
// line bytes, time steps and line events. Whatever the host sends, every
// telegram the device puts on the line must be well framed, its state must
// stay a legal one, and it must not send faster than its line rate.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "sick_lms_driver/commands.h"
#include "sick_lms_driver/emulator_device.h"
#include "sick_lms_driver/telegram.h"

#include "fuzz_check.h"

using namespace sick_lms_driver;

namespace
{

/// The host end of the line: keeps what the device wrote.
struct BufferEnd : WireEnd
{
  std::vector<uint8_t> bytes;
  uint32_t baud = 9600;
  std::size_t write(const uint8_t* b, std::size_t n) override
  {
    bytes.insert(bytes.end(), b, b + n);
    return n;
  }
  uint32_t hostBaud() const override { return baud; }
};

bool legalBaud(uint32_t b) { return b == 9600 || b == 19200 || b == 38400 || b == 500000; }

/// Reads the script; past its end every read is 0.
struct Script
{
  const uint8_t* p;
  std::size_t n;
  std::size_t off = 0;
  bool more() const { return off < n; }
  uint8_t byte() { return off < n ? p[off++] : 0; }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size)
{
  if (size < 2)
    return 0;
  Script in{ data, size };
  // Byte 0: start rate, power-on telegram, fault injection; byte 1: address.
  const uint8_t o = in.byte();
  EmulatorOptions opt;
  const uint32_t rates[4] = { 9600, 19200, 38400, 500000 };
  opt.baud = rates[o & 3];
  opt.send_power_on = (o & 4) != 0;
  opt.corrupt_every = (o & 8) ? 3 : 0;
  opt.garbage_every = (o & 16) ? 2 : 0;
  opt.drop_bytes = (o & 32) ? 0.01 : 0.0;
  opt.unplug_at = (o & 64) ? 0.05 : -1.0;
  opt.unplug_for = 0.02;
  opt.seed = 7;
  opt.address = in.byte() & 0x7F;
  EmulatorCounters counters;
  DeviceModel device(opt, counters);
  BufferEnd end;
  TelegramDecoder host(DecoderRole::kHost, opt.address);
  bool mismatch = false;  // the host sends at a rate the device is not at
  double t = 0.0;
  device.start(t);

  std::size_t decoded = 0;
  auto drain = [&]()
  {
    device.pump(t, end);
    host.setRequestPending(true);
    host.feedAll(end.bytes.data() + decoded, end.bytes.size() - decoded,
                 [&](DecodeEvent ev, const TelegramView& tv)
                 {
                   if (ev == DecodeEvent::kTelegram)
                   {
                     check(verifyFrame(tv.bytes(), tv.size()));
                     check(tv.size() <= kMaxFrameBytes);
                   }
                 });
    decoded = end.bytes.size();
    check(host.buffered() <= kMaxFrameBytes);
  };
  auto send = [&](const uint8_t* b, std::size_t n)
  {
    const uint32_t rate = mismatch ? (device.baud() == 9600 ? 38400 : 9600) : device.baud();
    end.baud = device.baud();
    device.receive(b, n, rate, t);
  };

  while (in.more())
  {
    const uint8_t k = in.byte();
    const unsigned arg = k >> 2;
    switch (k & 3)
    {
      case 0:  // a framed request: LEN byte, then the payload (command + data)
      {
        std::size_t len = in.byte();
        if (len == 0)
          len = kConfigSize + 1;  // room for a 77h block
        std::vector<uint8_t> payload(len);
        for (auto& b : payload)
          b = in.byte();
        const Frame f = encodeRequest(opt.address, payload.data(), payload.size());
        check(f.size == payload.size() + kFrameOverhead);
        // Split the telegram where the record says: the parser sees it in two reads.
        const std::size_t cut = arg % f.size;
        send(f.data(), cut);
        send(f.data() + cut, f.size - cut);
        break;
      }
      case 1:  // raw line bytes
      {
        uint8_t raw[64];
        const std::size_t n = arg + 1;
        for (std::size_t i = 0; i < n; ++i)
          raw[i] = in.byte();
        send(raw, n);
        break;
      }
      case 2:  // let (arg + 1) ms of device time pass, in 0.5 ms steps
        for (unsigned i = 0; i < 2 * (arg + 1); ++i)
        {
          t += 0.0005;
          const double wake = device.tick(t);
          check(!std::isnan(wake));
          const double unplug = device.takeUnplug(t);
          if (unplug >= 0.0)
          {
            t += unplug;
            device.lineReset(t);
          }
          drain();
        }
        break;
      default:  // line events
        switch (arg & 3)
        {
          case 0: mismatch = !mismatch; break;
          case 1: device.lineReset(t); break;
          case 2: device.requestUnplug(0.01 * (arg >> 2)); break;
          default: host.clear(); break;
        }
        break;
    }
    drain();
    check(legalBaud(device.baud()));
    check(device.angle() == 100 || device.angle() == 180);
    const uint16_t r = device.resolutionCentideg();
    check(r == 25 || r == 50 || r == 100);
    const uint8_t m = device.operatingMode();
    check(m == kModeInstallation || m == kModeOnRequest || m == kModeContinuous || m == kModePartialScans ||
          m == kModeDiagnostic);
    // The line carries at most the fastest rate's 10-bit bytes per second, plus
    // what one write slice may put out early.
    check(static_cast<double>(end.bytes.size()) <= 50000.0 * t + 2.0 * kMaxFrameBytes + 64.0);
  }
  const EmulatorStats s = counters.snapshot();
  check(s.scans_corrupted <= s.scans_sent);
  return 0;
}
