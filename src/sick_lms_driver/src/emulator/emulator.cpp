#include "sick_lms_driver/emulator.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>

#include "sick_lms_driver/commands.h"
#include "sick_lms_driver/scan_assembler.h"

namespace sick_lms_driver
{
namespace
{

double monotonicNow()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

uint32_t speedToBaud(speed_t s)
{
  switch (s)
  {
    case B1200: return 1200;
    case B2400: return 2400;
    case B4800: return 4800;
    case B9600: return 9600;
    case B19200: return 19200;
    case B38400: return 38400;
    case B57600: return 57600;
    case B115200: return 115200;
    case B230400: return 230400;
    case B460800: return 460800;
    case B500000: return 500000;
    case B921600: return 921600;
    case B1000000: return 1000000;
    default: return 0;
  }
}

// B1h data block (offsets 1..152) of a real unit; the emulator patches the
// fields that reflect its state (mode, variant, baud, units, ...).
const uint8_t kStatusTemplate[kStatusDataSize] = {
  0x56, 0x30, 0x32, 0x2e, 0x31, 0x39, 0x20, 0x25, 0x00, 0x30, 0x35, 0x32, 0x37, 0x30, 0x34, 0x39,
  0x37, 0x00, 0x92, 0x01, 0x00, 0x00, 0x1a, 0x01, 0x00, 0x00, 0xdf, 0x01, 0x00, 0x00, 0x9b, 0x02,
  0x00, 0x00, 0x77, 0x01, 0x11, 0x01, 0xc1, 0x01, 0x46, 0x01, 0xb0, 0x01, 0x52, 0x02, 0x67, 0x01,
  0xee, 0x01, 0xd8, 0x01, 0xd8, 0x01, 0x94, 0x02, 0x8b, 0x03, 0x65, 0x01, 0x65, 0x01, 0xb2, 0x01,
  0xb2, 0x01, 0x94, 0x00, 0x01, 0x00, 0x01, 0x00, 0x02, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00,
  0x00, 0x00, 0xa1, 0x00, 0x25, 0x01, 0x0c, 0x0b, 0x26, 0x01, 0x80, 0x0a, 0x99, 0x03, 0x99, 0x03,
  0x99, 0x03, 0x99, 0x03, 0x08, 0x04, 0x00, 0x03, 0x00, 0x02, 0xb4, 0x00, 0x32, 0x00, 0x02, 0x00,
  0x00, 0x00, 0x01, 0x19, 0x80, 0x02, 0x00, 0x00, 0x01, 0x01, 0x01, 0x56, 0x30, 0x32, 0x2e, 0x30,
  0x32, 0x20, 0x0b, 0x9e, 0x07, 0x00, 0xe3, 0xc4, 0x1e, 0x00, 0x54, 0xa3, 0x07, 0x00, 0x35, 0xcc,
  0x1e, 0x00, 0x52, 0x06, 0x8e, 0x06, 0x58, 0x02
};

// F4h block of an LMS291 with factory settings: no blanking, stop threshold
// 0x46 / standard sensitivity, no real-time indices, measuring mode 00h
// (80 m, fields A/B + dazzle), cm units, dazzle evaluation 2.
ConfigBlock factoryConfig()
{
  ConfigBlock c;
  c.raw.fill(0);
  c.raw[2] = 0x46;
  c.raw[32] = 0x02;
  return c;
}

constexpr double kResetDuration = 0.5;   // 91h -> 90h [s]
constexpr double kWriteSlice = 0.002;    // wire time written per write() call [s]
constexpr double kIdlePoll = 0.02;       // longest sleep of the device loop [s]
constexpr double kCatchUp = 0.15;        // wire time a late loop may catch up in one burst [s]
constexpr uint8_t kStatusOk = 0x10;

struct Segment
{
  std::vector<uint8_t> bytes;
  std::size_t offset = 0;
  bool stream = false;          // B0h stream data or injected garbage: dropped if a request arrives first
  uint32_t baud_after = 0;      // switch the device to this rate once written (0: keep)
  bool power_on_after = false;  // schedule the 90h power-on telegram once written
};

enum class StreamMode
{
  kOff,
  kFull,
  kPartial
};

}  // namespace

struct Lms2xxEmulator::Impl
{
  explicit Impl(const EmulatorOptions& o, std::atomic<uint32_t>& baud)
    : opt(o), device_baud(baud), rng(o.seed), decoder(DecoderRole::kDevice, o.address)
  {
  }

  EmulatorOptions opt;
  std::atomic<uint32_t>& device_baud;
  mutable std::mutex mutex;  // guards source, stats, slave_name
  std::shared_ptr<RangeSource> source = std::make_shared<OrchardScene>();
  EmulatorStats stats;
  std::string slave_name;
  std::thread thread;
  std::atomic<bool> stop_flag{ false };
  std::atomic<double> unplug_request{ -1.0 };

  int master = -1;
  int slave = -1;
  double t_start = 0.0;
  double replug_at = -1.0;
  bool auto_unplug_done = false;

  // Device state.
  std::mt19937 rng;
  TelegramDecoder decoder;
  uint8_t operating_mode = kModeOnRequest;
  bool installation = false;
  uint16_t angle_deg = 180;
  uint16_t resolution_centideg = 50;
  ConfigBlock config = factoryConfig();
  bool permanent_baud = false;
  StreamMode stream = StreamMode::kOff;
  uint64_t last_sent_rotation = 0;
  uint8_t telegram_index = 0;
  uint64_t scans_built = 0;
  double power_on_at = -1.0;

  std::deque<Segment> out;
  std::vector<Segment> spare;  // written segments kept for their buffers: no allocation per telegram
  std::vector<uint8_t> unwritten;
  double tx_free_at = 0.0;

  // ------------------------------------------------------------ pty
  bool createPty(std::string* error)
  {
    int m = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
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
    // Holding a slave fd keeps the line (and the host's termios) alive while
    // the host closes and reopens, and stops POLLHUP spinning on the master.
    int s = ::open(sname.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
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
    cfsetispeed(&t, B9600);
    cfsetospeed(&t, B9600);
    tcsetattr(s, TCSANOW, &t);
    struct stat st{};
    if (::lstat(opt.link.c_str(), &st) == 0)
    {
      if (!S_ISLNK(st.st_mode))
      {
        if (error)
          *error = opt.link + " exists and is not a symlink";
        ::close(s);
        ::close(m);
        return false;
      }
      ::unlink(opt.link.c_str());
    }
    if (::symlink(sname.c_str(), opt.link.c_str()) != 0)
    {
      if (error)
        *error = "symlink " + opt.link + ": " + std::strerror(errno);
      ::close(s);
      ::close(m);
      return false;
    }
    master = m;
    slave = s;
    decoder.clear();
    out.clear();
    unwritten.clear();
    tx_free_at = monotonicNow();
    std::lock_guard<std::mutex> lock(mutex);
    slave_name = sname;
    return true;
  }

  void closePty(bool remove_link)
  {
    if (master >= 0)
      ::close(master);
    if (slave >= 0)
      ::close(slave);
    master = slave = -1;
    out.clear();
    unwritten.clear();
    if (remove_link)
    {
      struct stat st{};
      if (::lstat(opt.link.c_str(), &st) == 0 && S_ISLNK(st.st_mode))
        ::unlink(opt.link.c_str());
    }
    std::lock_guard<std::mutex> lock(mutex);
    slave_name.clear();
  }

  uint32_t hostBaud() const
  {
    termios t{};
    if (master < 0 || tcgetattr(master, &t) != 0)
      return 0;
    return speedToBaud(cfgetospeed(&t));
  }

  // ------------------------------------------------------------ output
  Segment newSegment()
  {
    if (spare.empty())
      return Segment();
    Segment s = std::move(spare.back());
    spare.pop_back();
    s.bytes.clear();
    s.offset = 0;
    s.stream = false;
    s.baud_after = 0;
    s.power_on_after = false;
    return s;
  }

  void recycle(Segment&& s)
  {
    if (spare.size() < 16)
      spare.push_back(std::move(s));
  }

  void enqueue(const Frame& f, bool stream_data = false)
  {
    if (out.empty() && !stream_data)
      tx_free_at = std::max(tx_free_at, monotonicNow());
    Segment s = newSegment();
    s.bytes.assign(f.bytes.begin(), f.bytes.begin() + f.size);
    s.stream = stream_data;
    out.push_back(std::move(s));
  }

  void enqueueByte(uint8_t b)
  {
    if (out.empty())
      tx_free_at = std::max(tx_free_at, monotonicNow());
    Segment s = newSegment();
    s.bytes.push_back(b);
    out.push_back(std::move(s));
  }

  void reply(const std::vector<uint8_t>& payload)
  {
    enqueue(encodeReply(opt.address, payload.data(), payload.size(), kStatusOk));
  }

  void dropUnsentStream()
  {
    // A request pre-empts stream data not yet on the wire; a telegram already
    // half sent is finished first so the host never sees a truncated frame.
    for (auto it = out.begin(); it != out.end();)
    {
      if (it->stream && it->offset == 0)
      {
        recycle(std::move(*it));
        it = out.erase(it);
      }
      else
        ++it;
    }
  }

  /// Writes what the line can carry by now; returns the time of the next write.
  double pump(double now)
  {
    // Bytes already "on the wire" that a full pty buffer did not take yet:
    // they are delivered late rather than lost, so a host stalled by the
    // scheduler does not see truncated telegrams.
    if (!unwritten.empty())
    {
      const ssize_t w = ::write(master, unwritten.data(), unwritten.size());
      if (w > 0)
        unwritten.erase(unwritten.begin(), unwritten.begin() + w);
      if (!unwritten.empty())
        return now + 0.001;
    }
    while (!out.empty())
    {
      const uint32_t baud = device_baud.load();
      const double byte_time = 10.0 / baud;
      if (tx_free_at > now + 0.001)
        return tx_free_at - 0.001;
      const double base = std::max(tx_free_at, now - kCatchUp);
      std::size_t budget = static_cast<std::size_t>((now + kWriteSlice - base) / byte_time);
      budget = std::max<std::size_t>(budget, 1);
      Segment& seg = out.front();
      const std::size_t n = std::min(budget, seg.bytes.size() - seg.offset);
      const bool mismatch = hostBaud() != baud;
      uint8_t buf[kMaxFrameBytes];
      std::size_t k = 0;
      for (std::size_t i = 0; i < n; ++i)
      {
        uint8_t b = seg.bytes[seg.offset + i];
        if (opt.drop_bytes > 0.0 && std::uniform_real_distribution<double>(0.0, 1.0)(rng) < opt.drop_bytes)
        {
          std::lock_guard<std::mutex> lock(mutex);
          ++stats.bytes_dropped;
          continue;
        }
        if (mismatch)
        {
          // A receiver at the wrong rate loses about half the bytes (framing
          // errors) and samples the rest into different values.
          if (rng() & 1u)
            continue;
          b = static_cast<uint8_t>(rng());
        }
        buf[k++] = b;
      }
      // The device switches rate as the last byte of an A0h answer leaves:
      // publish the new rate before that byte can reach the host, so that a
      // host that has read the answer never sees the old rate.
      if (seg.offset + n >= seg.bytes.size() && seg.baud_after != 0)
        device_baud.store(seg.baud_after);
      if (k > 0)
      {
        const ssize_t w = ::write(master, buf, k);
        const std::size_t done = w > 0 ? static_cast<std::size_t>(w) : 0;
        if (done < k)
          unwritten.assign(buf + done, buf + k);
      }
      seg.offset += n;
      tx_free_at = base + n * byte_time;
      if (seg.offset >= seg.bytes.size())
      {
        const uint32_t next_baud = seg.baud_after;
        const bool power_on = seg.power_on_after;
        recycle(std::move(out.front()));
        out.pop_front();
        if (next_baud != 0)
        {
          device_baud.store(next_baud);
          tx_free_at = std::max(tx_free_at, now);
        }
        if (power_on)
          power_on_at = now + kResetDuration;
      }
      if (!unwritten.empty())
        return now + 0.001;
    }
    return now + kIdlePoll;
  }

  // ------------------------------------------------------------ scans
  int rotationsPerScan() const
  {
    if (stream == StreamMode::kPartial)
      return 1;
    return resolution_centideg == 100 ? 1 : (resolution_centideg == 50 ? 2 : 4);
  }

  uint64_t completedRotations(double now) const
  {
    return static_cast<uint64_t>(std::floor((now - t_start) / kRotationPeriod));
  }

  Frame buildScan(bool partial, uint64_t rotation)
  {
    float ranges[kMaxValuesPerTelegram];
    std::size_t n = 0;
    double angle_min = 0.0, inc = 0.0;
    uint8_t raster = 0;
    if (partial)
    {
      raster = static_cast<uint8_t>(rotation % 4);
      n = raster == 0 ? 181 : 180;
      angle_min = (-90.0 + 0.25 * raster) * M_PI / 180.0;
      inc = M_PI / 180.0;
    }
    else
    {
      const double res = resolution_centideg / 100.0;
      n = static_cast<std::size_t>(std::lround(angle_deg / res)) + 1;
      angle_min = -0.5 * angle_deg * M_PI / 180.0;
      inc = res * M_PI / 180.0;
    }
    {
      std::shared_ptr<RangeSource> src;
      {
        std::lock_guard<std::mutex> lock(mutex);
        src = source;
      }
      src->fill(angle_min, inc, n, ranges);
    }
    const int bits = rangeBitsForMode(config.measuringMode());
    const Units units = config.units();
    uint16_t words[kMaxValuesPerTelegram];
    for (std::size_t i = 0; i < n; ++i)
      words[i] = metresToRange(ranges[i], bits, units);
    uint8_t idx[2] = { static_cast<uint8_t>(rotation & 0xFF), telegram_index };
    const bool indices = config.realTimeIndices();
    ++telegram_index;
    return encodeScan(opt.address, words, n, units, partial, raster, indices ? idx : nullptr, kStatusOk);
  }

  void enqueueScanTelegram(bool partial, uint64_t rotation)
  {
    Frame f = buildScan(partial, rotation);
    ++scans_built;
    if (opt.garbage_every > 0 && scans_built % opt.garbage_every == 0)
    {
      Segment g = newSegment();
      g.stream = true;
      const int len = 8 + static_cast<int>(rng() % 33);
      for (int i = 0; i < len; ++i)
      {
        const uint32_t r = rng() % 8;
        g.bytes.push_back(r == 0 ? kStx : r == 1 ? 0x80 : r == 2 ? kAck : r == 3 ? kNak : static_cast<uint8_t>(rng()));
      }
      out.push_back(std::move(g));
      std::lock_guard<std::mutex> lock(mutex);
      ++stats.garbage_bursts;
    }
    bool corrupt = opt.corrupt_every > 0 && scans_built % opt.corrupt_every == 0;
    if (corrupt)
      f.bytes[f.size - 2] ^= 0x5A;
    enqueue(f, true);
    std::lock_guard<std::mutex> lock(mutex);
    ++stats.scans_sent;
    if (corrupt)
      ++stats.scans_corrupted;
  }

  /// Streams scans on the device's own timeline: scan k goes out when it is
  /// complete and the line is free, and then the newest complete scan is the
  /// one sent. Decisions use emulated line time, not the moment this thread
  /// woke up, so scheduling jitter does not change the rate or skip rotations.
  double streamTick(double now)
  {
    if (stream == StreamMode::kOff || installation)
      return now + kIdlePoll;
    if (!out.empty())
      return std::max(now + 0.0005, tx_free_at);
    const uint64_t r = static_cast<uint64_t>(rotationsPerScan());
    const double next_complete = t_start + static_cast<double>(last_sent_rotation + r) * kRotationPeriod;
    double line = std::max(tx_free_at, next_complete);
    if (line > now)
      return line;
    line = std::max(line, now - kCatchUp);
    const uint64_t pick = std::max<uint64_t>(last_sent_rotation + r, (completedRotations(line) / r) * r);
    last_sent_rotation = pick;
    tx_free_at = line;
    enqueueScanTelegram(stream == StreamMode::kPartial, pick);
    return now;
  }

  void startStream(StreamMode m, double now)
  {
    stream = m;
    const uint64_t r = static_cast<uint64_t>(rotationsPerScan());
    last_sent_rotation = (completedRotations(now) / r) * r;
  }

  // ------------------------------------------------------------ requests
  std::vector<uint8_t> statusBlock() const
  {
    std::vector<uint8_t> p(1 + kStatusDataSize);
    p[0] = kReplyStatus;
    std::memcpy(p.data() + 1, kStatusTemplate, kStatusDataSize);
    uint8_t* s = p.data();  // offsets from the B1h byte
    const std::size_t v = opt.type.rfind(';');
    std::string version = v == std::string::npos ? "V02.10 " : opt.type.substr(v + 1);
    version.resize(7, ' ');
    std::memcpy(s + 1, version.data(), 7);
    s[8] = installation ? static_cast<uint8_t>(kModeInstallation) : operating_mode;
    s[9] = 0;
    const char serial[] = "LMS291EM";
    std::memcpy(s + 10, serial, 8);
    s[102] = config.measuringMode();
    s[107] = angle_deg & 0xFF;
    s[108] = angle_deg >> 8;
    s[109] = resolution_centideg & 0xFF;
    s[110] = resolution_centideg >> 8;
    const uint16_t code = baudToBaudCode(device_baud.load());
    s[116] = code & 0xFF;
    s[117] = code >> 8;
    s[119] = permanent_baud ? 1 : 0;
    s[120] = opt.address;
    s[122] = static_cast<uint8_t>(config.units());
    s[123] = 1;
    return p;
  }

  void incorrect()
  {
    reply({ kReplyIncorrect });
    std::lock_guard<std::mutex> lock(mutex);
    ++stats.incorrect;
  }

  void handleSwitchMode(const TelegramView& t, double now)
  {
    const uint8_t* d = t.data();
    const std::size_t n = t.dataSize();
    if (n < 1)
      return incorrect();
    const uint8_t sub = d[0];
    if (sub == kModeInstallation || sub == kModeTestPassword)
    {
      if (n != 9)
        return incorrect();
      const bool ok = std::memcmp(d + 1, kDefaultPassword, 8) == 0;
      if (ok && sub == kModeInstallation)
      {
        installation = true;
        stream = StreamMode::kOff;
      }
      return reply({ kReplySwitchMode, static_cast<uint8_t>(ok ? 0x00 : 0x01) });
    }
    if (n != 1)
      return incorrect();
    if (const uint32_t baud = modeToBaud(sub))
    {
      // The answer goes out at the old rate; the switch follows it.
      Frame f = encodeReply(opt.address, std::vector<uint8_t>{ kReplySwitchMode, 0x00 }.data(), 2, kStatusOk);
      Segment s = newSegment();
      s.bytes.assign(f.bytes.begin(), f.bytes.begin() + f.size);
      s.baud_after = baud;
      out.push_back(std::move(s));
      std::lock_guard<std::mutex> lock(mutex);
      ++stats.baud_switches;
      return;
    }
    switch (sub)
    {
      case kModeContinuous:
      case kModePartialScans:
        installation = false;
        operating_mode = sub;
        reply({ kReplySwitchMode, 0x00 });
        startStream(sub == kModeContinuous ? StreamMode::kFull : StreamMode::kPartial, now);
        return;
      case kModeOnRequest:
      case kModeDiagnostic:
        installation = false;
        operating_mode = sub;
        stream = StreamMode::kOff;
        return reply({ kReplySwitchMode, 0x00 });
      default:
        return incorrect();
    }
  }

  void handleRequest(const TelegramView& t, double now)
  {
    {
      std::lock_guard<std::mutex> lock(mutex);
      ++stats.requests;
    }
    dropUnsentStream();
    enqueueByte(kAck);
    const uint8_t* d = t.data();
    const std::size_t n = t.dataSize();
    switch (t.command())
    {
      case kCmdReset:
      {
        if (n != 0)
          return incorrect();
        stream = StreamMode::kOff;
        installation = false;
        operating_mode = kModeOnRequest;
        Frame f = encodeReply(opt.address, std::vector<uint8_t>{ kReplyResetAck }.data(), 1, kStatusOk);
        Segment s = newSegment();
        s.bytes.assign(f.bytes.begin(), f.bytes.begin() + f.size);
        s.power_on_after = true;
        out.push_back(std::move(s));
        return;
      }
      case kCmdSwitchMode:
        return handleSwitchMode(t, now);
      case kCmdRequestValues:
        if (n != 1 || (d[0] != kValuesFullScan && d[0] != kValuesInterlaced) || installation)
          return incorrect();
        {
          Frame f = buildScan(d[0] == kValuesInterlaced, completedRotations(now));
          enqueue(f);
        }
        return;
      case kCmdStatus:
        if (n != 0)
          return incorrect();
        return reply(statusBlock());
      case kCmdErrorLog:
        if (n != 0)
          return incorrect();
        // Two entries that are no longer relevant, as a unit after a service.
        return reply({ kReplyErrorLog, 0x84, 0x16, 0x84, 0x31 });
      case kCmdType:
        if (n != 0)
          return incorrect();
        {
          std::vector<uint8_t> p{ kReplyType };
          p.insert(p.end(), opt.type.begin(), opt.type.end());
          return reply(p);
        }
      case kCmdVariant:
      {
        if (n != 4)
          return incorrect();
        const uint16_t a = static_cast<uint16_t>(d[0] | (d[1] << 8));
        const uint16_t r = static_cast<uint16_t>(d[2] | (d[3] << 8));
        const bool ok = makeVariant(a, r).size != 0;
        if (ok)
        {
          angle_deg = a;
          resolution_centideg = r;
          // The unit stops streaming when its variant changes mid-stream.
          stream = StreamMode::kOff;
          if (operating_mode == kModeContinuous || operating_mode == kModePartialScans)
            operating_mode = kModeOnRequest;
        }
        return reply({ kReplyVariant, static_cast<uint8_t>(ok ? 1 : 0), static_cast<uint8_t>(angle_deg & 0xFF),
                       static_cast<uint8_t>(angle_deg >> 8), static_cast<uint8_t>(resolution_centideg & 0xFF),
                       static_cast<uint8_t>(resolution_centideg >> 8) });
      }
      case kCmdPermanentBaud:
        if (n != 1 || d[0] > 1)
          return incorrect();
        permanent_baud = d[0] == 1;
        return reply({ kReplyPermanentBaud, 0x01 });
      case kCmdReadConfig:
        if (n != 0)
          return incorrect();
        {
          std::vector<uint8_t> p{ kReplyConfig };
          p.insert(p.end(), config.raw.begin(), config.raw.end());
          return reply(p);
        }
      case kCmdWriteConfig:
      {
        if (n != kConfigSize)
          return incorrect();
        ConfigBlock c;
        std::copy(d, d + kConfigSize, c.raw.begin());
        const bool valid_mode = c.measuringMode() <= 0x06 || c.measuringMode() == 0x0F;
        const bool accept = installation && valid_mode && c.raw[6] <= 1;
        if (accept)
          config = c;
        std::vector<uint8_t> p{ kReplyWriteConfig, static_cast<uint8_t>(accept ? 1 : 0) };
        p.insert(p.end(), config.raw.begin(), config.raw.end());
        return reply(p);
      }
      default:
        return incorrect();
    }
  }

  void handleInput(double now)
  {
    uint8_t buf[1024];
    for (;;)
    {
      const ssize_t r = ::read(master, buf, sizeof(buf));
      if (r <= 0)
        return;
      std::size_t n = static_cast<std::size_t>(r);
      if (hostBaud() != device_baud.load())
      {
        // Host and device disagree on the rate: what arrives is noise.
        std::size_t k = 0;
        for (std::size_t i = 0; i < n; ++i)
          if (rng() & 1u)
            buf[k++] = static_cast<uint8_t>(rng());
        std::lock_guard<std::mutex> lock(mutex);
        stats.mismatched_bytes += n;
        n = k;
      }
      decoder.feedAll(buf, n, [&](DecodeEvent ev, const TelegramView& t) {
        if (ev == DecodeEvent::kTelegram)
        {
          handleRequest(t, now);
        }
        else if (ev == DecodeEvent::kCrcError)
        {
          dropUnsentStream();
          enqueueByte(kNak);
          std::lock_guard<std::mutex> lock(mutex);
          ++stats.naks;
        }
      });
    }
  }

  // ------------------------------------------------------------ main loop
  void doUnplug(double now, double seconds)
  {
    closePty(true);
    replug_at = now + std::max(0.0, seconds);
    std::lock_guard<std::mutex> lock(mutex);
    ++stats.unplugs;
  }

  void run()
  {
    while (!stop_flag.load())
    {
      double now = monotonicNow();
      const double req = unplug_request.exchange(-1.0);
      if (req >= 0.0 && master >= 0)
        doUnplug(now, req);
      if (!auto_unplug_done && opt.unplug_at >= 0.0 && now - t_start >= opt.unplug_at)
      {
        auto_unplug_done = true;
        if (master >= 0)
          doUnplug(now, opt.unplug_for);
      }
      if (master < 0)
      {
        if (now >= replug_at)
        {
          if (!createPty(nullptr))
            replug_at = now + 0.1;
        }
        else
        {
          std::this_thread::sleep_for(std::chrono::duration<double>(std::min(kIdlePoll, replug_at - now)));
        }
        continue;
      }
      if (power_on_at >= 0.0 && now >= power_on_at)
      {
        power_on_at = -1.0;
        device_baud.store(permanent_baud ? device_baud.load() : 9600);
        std::vector<uint8_t> p{ kReplyPowerOn };
        p.insert(p.end(), opt.type.begin(), opt.type.end());
        reply(p);
      }
      double wake = streamTick(now);
      wake = std::min(wake, pump(now));
      if (power_on_at >= 0.0)
        wake = std::min(wake, power_on_at);
      if (opt.unplug_at >= 0.0 && !auto_unplug_done)
        wake = std::min(wake, t_start + opt.unplug_at);
      now = monotonicNow();
      const int timeout_ms =
          static_cast<int>(std::ceil(std::max(0.0, std::min(wake - now, kIdlePoll)) * 1000.0));
      pollfd pfd{ master, POLLIN, 0 };
      const int pr = ::poll(&pfd, 1, timeout_ms);
      if (pr > 0 && (pfd.revents & POLLIN))
        handleInput(monotonicNow());
    }
    closePty(true);
  }
};

Lms2xxEmulator::Lms2xxEmulator(const EmulatorOptions& options) : impl_(new Impl(options, device_baud_))
{
  device_baud_.store(options.baud);
}

Lms2xxEmulator::~Lms2xxEmulator() { stop(); }

bool Lms2xxEmulator::start(std::string* error)
{
  if (running_.load())
    return true;
  if (impl_->opt.link.empty())
  {
    if (error)
      *error = "no link path given";
    return false;
  }
  if (!baudToBaudCode(impl_->opt.baud))
  {
    if (error)
      *error = "unsupported baud rate " + std::to_string(impl_->opt.baud);
    return false;
  }
  if (!impl_->createPty(error))
    return false;
  impl_->t_start = monotonicNow();
  if (impl_->opt.send_power_on)
  {
    std::vector<uint8_t> p{ kReplyPowerOn };
    p.insert(p.end(), impl_->opt.type.begin(), impl_->opt.type.end());
    impl_->reply(p);
  }
  impl_->stop_flag.store(false);
  running_.store(true);
  impl_->thread = std::thread([this] { impl_->run(); });
  return true;
}

void Lms2xxEmulator::stop()
{
  if (!running_.load())
    return;
  impl_->stop_flag.store(true);
  if (impl_->thread.joinable())
    impl_->thread.join();
  running_.store(false);
}

void Lms2xxEmulator::setRangeSource(std::shared_ptr<RangeSource> source)
{
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->source = source ? std::move(source) : std::make_shared<OrchardScene>();
}

void Lms2xxEmulator::unplug(double seconds) { impl_->unplug_request.store(std::max(0.0, seconds)); }

EmulatorStats Lms2xxEmulator::stats() const
{
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->stats;
}

std::string Lms2xxEmulator::slaveName() const
{
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->slave_name;
}

double Lms2xxEmulator::streamPeriod(std::size_t values, int rotations, uint32_t baud)
{
  const double native = rotations * kRotationPeriod;
  const double wire = static_cast<double>(scanFrameBytes(values)) * 10.0 / static_cast<double>(baud);
  return std::max(native, wire);
}

}  // namespace sick_lms_driver
