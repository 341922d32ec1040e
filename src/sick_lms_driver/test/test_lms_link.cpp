/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * LmsLink (the request/acknowledge layer) on a real pty against a scripted device:
 * ACK + reply, NAK then retry, 92h, silence, a stop request during a wait, a
 * hang-up, unsolicited telegrams, and a port that cannot be opened.
 */
#include "sick_lms_driver/lms_link.h"

#include <gtest/gtest.h>

#include <atomic>
#include <deque>
#include <mutex>
#include <thread>

#include "sick_lms_driver/commands.h"
#include "test_util.h"

using namespace sick_lms_driver;
using sick_lms_driver::test::PtyPair;

namespace
{
/// Records what the link reports.
struct Recorder : LinkListener
{
  std::vector<uint8_t> statuses;
  std::vector<std::vector<uint8_t>> telegrams;
  std::vector<LmsLink::Clock::time_point> first_bytes;
  DecoderStats stats;
  int timeouts = 0;
  std::vector<std::string> errors;

  void onStatusByte(uint8_t s) override { statuses.push_back(s); }
  void onTelegram(const TelegramView& t, LmsLink::Clock::time_point first) override
  {
    telegrams.emplace_back(t.bytes(), t.bytes() + t.size());
    first_bytes.push_back(first);
  }
  void onDecoderStats(const DecoderStats& s) override { stats = s; }
  void onRequestTimeout() override { ++timeouts; }
  void onError(const std::string& e) override { errors.push_back(e); }
};

std::vector<uint8_t> bytesOf(const Frame& f) { return std::vector<uint8_t>(f.bytes.begin(), f.bytes.begin() + f.size); }

std::vector<uint8_t> reply(const std::vector<uint8_t>& payload, uint8_t status = 0x10)
{
  return bytesOf(encodeReply(0, payload.data(), payload.size(), status));
}

/// The device end: answers the Nth request with the Nth scripted answer (empty = silence).
class ScriptedDevice
{
public:
  explicit ScriptedDevice(PtyPair& pty) : pty_(pty) {}
  ~ScriptedDevice() { stop(); }
  void start(std::deque<std::vector<uint8_t>> answers)
  {
    answers_ = std::move(answers);
    run_ = true;
    thread_ = std::thread([this] { loop(); });
  }
  void stop()
  {
    run_ = false;
    if (thread_.joinable())
      thread_.join();
  }
  int requests() const { return requests_.load(); }

private:
  void loop()
  {
    TelegramDecoder dec(DecoderRole::kDevice, 0);
    while (run_)
    {
      const std::vector<uint8_t> in = pty_.read(1, 0.01);
      dec.feedAll(in.data(), in.size(),
                  [this](DecodeEvent ev, const TelegramView&)
                  {
                    if (ev != DecodeEvent::kTelegram)
                      return;
                    ++requests_;
                    if (answers_.empty())
                      return;
                    const std::vector<uint8_t> a = answers_.front();
                    answers_.pop_front();
                    if (!a.empty())
                      pty_.write(a);
                  });
    }
  }

  PtyPair& pty_;
  std::deque<std::vector<uint8_t>> answers_;
  std::atomic<bool> run_{ false };
  std::atomic<int> requests_{ 0 };
  std::thread thread_;
};

class LinkTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    ASSERT_TRUE(pty_.open());
    ASSERT_EQ(link_.open(pty_.slavePath(), 38400), Outcome::kOk);
  }
  std::vector<uint8_t> ackThen(const std::vector<uint8_t>& r)
  {
    std::vector<uint8_t> a{ kAck };
    a.insert(a.end(), r.begin(), r.end());
    return a;
  }

  PtyPair pty_;
  StopSignal stop_;
  Recorder rec_;
  LmsLink link_{ 0, stop_, rec_ };
  ScriptedDevice device_{ pty_ };
};

TEST_F(LinkTest, AckThenReplyIsOk)
{
  device_.start({ ackThen(reply({ kReplyType, 'L', 'M', 'S' }, 0x10)) });
  ReplyFrame r;
  EXPECT_EQ(link_.request(makeTypeRequest(), kReplyType, 1.0, &r, 3), Outcome::kOk);
  std::string type;
  ASSERT_TRUE(decodeTypeString(r.view(), &type));
  EXPECT_EQ(type, "LMS");
  EXPECT_EQ(device_.requests(), 1);
  ASSERT_EQ(rec_.statuses.size(), 1u);
  EXPECT_EQ(rec_.statuses[0], 0x10);
  EXPECT_TRUE(rec_.telegrams.empty()) << "the reply went to the request, not the listener";
  EXPECT_EQ(rec_.timeouts, 0);
}

TEST_F(LinkTest, NakIsRetried)
{
  device_.start({ { kNak }, ackThen(reply({ kReplyStatus, 1 })) });
  ReplyFrame r;
  EXPECT_EQ(link_.request(makeStatusRequest(), kReplyStatus, 1.0, &r, 3), Outcome::kOk);
  EXPECT_EQ(device_.requests(), 2);
  EXPECT_EQ(rec_.stats.naks, 1u);
}

TEST_F(LinkTest, NakOnEveryTryIsNak)
{
  device_.start({ { kNak }, { kNak } });
  EXPECT_EQ(link_.request(makeStatusRequest(), kReplyStatus, 1.0, nullptr, 2), Outcome::kNak);
  EXPECT_EQ(device_.requests(), 2);
}

TEST_F(LinkTest, IncorrectCommandIsRejectedWithoutRetry)
{
  device_.start({ ackThen(reply({ kReplyIncorrect })) });
  EXPECT_EQ(link_.request(makeStatusRequest(), kReplyStatus, 1.0, nullptr, 3), Outcome::kRejected);
  EXPECT_EQ(device_.requests(), 1);
  Frame empty;
  EXPECT_EQ(link_.request(empty, kReplyStatus, 1.0, nullptr, 3), Outcome::kRejected);
}

TEST_F(LinkTest, SilenceTimesOutOnEveryTryAndCountsUnlessProbing)
{
  device_.start({});
  EXPECT_EQ(link_.request(makeStatusRequest(), kReplyStatus, 1.0, nullptr, 2), Outcome::kTimeout);
  EXPECT_EQ(device_.requests(), 2);
  EXPECT_EQ(rec_.timeouts, 2);
  link_.setProbing(true);
  EXPECT_EQ(link_.request(makeStatusRequest(), kReplyStatus, 1.0, nullptr, 1), Outcome::kTimeout);
  EXPECT_EQ(rec_.timeouts, 2) << "timeouts while probing rates are expected, not counted";
}

TEST_F(LinkTest, StopEndsAWaitWithStopping)
{
  // ACK, but the reply never comes: the link waits for it until the stop.
  device_.start({ { kAck } });
  std::thread stopper(
      [this]
      {
        test::waitFor([this] { return device_.requests() > 0; }, 2.0);
        stop_.request();
      });
  EXPECT_EQ(link_.request(makeStatusRequest(), kReplyStatus, 30.0, nullptr, 3), Outcome::kStopping);
  stopper.join();
  EXPECT_EQ(device_.requests(), 1);
  EXPECT_EQ(link_.readSome(1.0), Outcome::kStopping);
  EXPECT_FALSE(stop_.sleepFor(10.0));
}

TEST_F(LinkTest, HangUpIsDeviceLost)
{
  pty_.closeMaster();
  EXPECT_EQ(link_.request(makeStatusRequest(), kReplyStatus, 1.0, nullptr, 3), Outcome::kDeviceLost);
  ASSERT_FALSE(rec_.errors.empty());
  EXPECT_NE(rec_.errors.back().find("device lost"), std::string::npos) << rec_.errors.back();
}

TEST_F(LinkTest, UnsolicitedTelegramsGoToTheListenerWithTheirFirstByteTime)
{
  const std::vector<uint8_t> b0 = reply({ kReplyValues, 0x01, 0x00, 0x34, 0x12 }, 0x10);
  const auto before = LmsLink::Clock::now();
  ASSERT_TRUE(pty_.write(b0));
  ASSERT_TRUE(test::waitFor([this] { return link_.readSome(0.05) == Outcome::kOk && !rec_.telegrams.empty(); }, 2.0));
  EXPECT_EQ(rec_.telegrams[0], b0);
  EXPECT_GE(rec_.first_bytes[0], before - std::chrono::milliseconds(10));
  EXPECT_LE(rec_.first_bytes[0], LmsLink::Clock::now());
  EXPECT_EQ(link_.arrival().received(), b0.size());
}

TEST(LinkOpen, MissingPortIsDeviceLostWithTheReason)
{
  StopSignal stop;
  Recorder rec;
  LmsLink link(0, stop, rec);
  EXPECT_EQ(link.open("/nonexistent/ttyLMS", 9600), Outcome::kDeviceLost);
  ASSERT_EQ(rec.errors.size(), 1u);
  EXPECT_NE(rec.errors[0].find("/nonexistent/ttyLMS"), std::string::npos) << rec.errors[0];
  EXPECT_FALSE(link.isOpen());
  EXPECT_EQ(link.readSome(0.01), Outcome::kDeviceLost);
  EXPECT_STREQ(toString(Outcome::kStopping), "stopping");
}

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
