/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
// libFuzzer harness: the streaming decoder (both roles, any chunking, with
// and without a pending request) and every reply decoder and the scan
// assembler on what it delivers. Invariants violated -> abort.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "sick_lms_driver/commands.h"
#include "sick_lms_driver/replies.h"
#include "sick_lms_driver/scan_assembler.h"
#include "sick_lms_driver/telegram.h"

#include "fuzz_check.h"

using namespace sick_lms_driver;

namespace
{

void decodeReplies(const TelegramView& t, ScanAssembler* assemblers)
{
  check(t.size() <= kMaxFrameBytes);
  check(verifyFrame(t.bytes(), t.size()));
  check(t.dataSize() + kFrameOverhead + 2 == t.size());
  for (uint8_t mode : { 0x00, 0x04, 0x05, 0x0F })
  {
    ScanData s;
    if (decodeScan(t, mode, &s))
    {
      check(s.size <= kMaxValuesPerTelegram);
      float m[kMaxValuesPerTelegram];
      scanToMetres(s, m);
      for (int i = 0; i < 3; ++i)
      {
        AssembledScan out;
        if (assemblers[i].add(s, &out))
          check(out.size <= kMaxScanValues && out.size > 0);
      }
    }
  }
  ModeSwitchReply a0;
  decodeModeSwitch(t, &a0);
  StatusReply st;
  decodeStatus(t, &st);
  VariantReply v;
  decodeVariant(t, &v);
  ConfigBlock c;
  decodeConfig(t, &c);
  ConfigWriteReply w;
  decodeConfigWrite(t, &w);
  std::vector<ErrorEntry> e;
  decodeErrorLog(t, &e);
  std::string type;
  decodeTypeString(t, &type);
  isIncorrectCommand(t);
  isResetAck(t);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size)
{
  if (size < 1)
    return 0;
  // First byte: bit 0 request pending, bits 1-7 chunk size - 1 (0 = all at once).
  const bool pending = (data[0] & 1) != 0;
  const std::size_t chunk = (data[0] >> 1) == 0 ? size : (data[0] >> 1);
  ++data;
  --size;

  ScanAssembler assemblers[3] = { ScanAssembler(1.0), ScanAssembler(0.5), ScanAssembler(0.25) };
  TelegramDecoder host(DecoderRole::kHost, 0);
  TelegramDecoder device(DecoderRole::kDevice, 0);
  host.setRequestPending(pending);
  std::size_t off = 0;
  while (off < size)
  {
    const std::size_t n = std::min(chunk, size - off);
    host.feedAll(data + off, n,
                 [&](DecodeEvent ev, const TelegramView& t)
                 {
                   if (ev == DecodeEvent::kTelegram)
                     decodeReplies(t, assemblers);
                   if (ev == DecodeEvent::kAck || ev == DecodeEvent::kNak)
                     host.setRequestPending(pending);
                 });
    check(host.buffered() <= kMaxFrameBytes);
    device.feedAll(data + off, n,
                   [&](DecodeEvent ev, const TelegramView& t)
                   {
                     if (ev == DecodeEvent::kTelegram)
                     {
                       check(verifyFrame(t.bytes(), t.size()));
                       check(t.dataSize() + kFrameOverhead + 1 == t.size());
                     }
                   });
    check(device.buffered() <= kMaxFrameBytes);
    off += n;
  }
  // The reply decoders must also survive any view whose LEN fits, CRC or not.
  if (size >= kFrameOverhead + 1 && size <= kMaxFrameBytes)
  {
    const TelegramView raw(data, size, true);
    if (raw.valid())
    {
      ScanData s;
      for (uint8_t mode : { 0x00, 0x04, 0x0F })
        if (decodeScan(raw, mode, &s))
          check(s.size <= kMaxValuesPerTelegram);
      StatusReply st;
      decodeStatus(raw, &st);
      ConfigWriteReply w;
      decodeConfigWrite(raw, &w);
      std::vector<ErrorEntry> e;
      decodeErrorLog(raw, &e);
      std::string type;
      decodeTypeString(raw, &type);
    }
  }
  const DecoderStats& s = host.stats();
  check(s.bytes_discarded <= size);
  return 0;
}
