/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sick_lms_driver/lms_driver_ros.h"

#include <boost/make_shared.hpp>
#include <std_msgs/Float64.h>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

namespace sick_lms_driver
{
namespace
{
std::string typeName(XmlRpc::XmlRpcValue::Type t)
{
  switch (t)
  {
    case XmlRpc::XmlRpcValue::TypeBoolean: return "a bool";
    case XmlRpc::XmlRpcValue::TypeInt: return "an int";
    case XmlRpc::XmlRpcValue::TypeDouble: return "a double";
    case XmlRpc::XmlRpcValue::TypeString: return "a string";
    default: return "a structure";
  }
}

/// Typed parameter reads that refuse a wrong type instead of silently using the default;
/// an unset parameter leaves the value as it is. Every name read goes to `names`.
struct ParamReader
{
  ros::NodeHandle& pnh;
  std::vector<std::string>* names;

  // false if the parameter is not set
  bool fetch(const std::string& name, XmlRpc::XmlRpcValue::Type want, XmlRpc::XmlRpcValue* v)
  {
    if (!get(name, v))
      return false;
    if (v->getType() != want)
      throw BadParameter(name, "must be " + typeName(want) + ", got " + typeName(v->getType()));
    return true;
  }

  bool get(const std::string& name, XmlRpc::XmlRpcValue* v)
  {
    if (names)
      names->push_back(name);
    return pnh.getParam(name, *v);
  }

  void readString(const std::string& name, std::string* value)
  {
    XmlRpc::XmlRpcValue v;
    if (fetch(name, XmlRpc::XmlRpcValue::TypeString, &v))
      *value = static_cast<std::string>(v);
  }

  void readInt(const std::string& name, int* value)
  {
    XmlRpc::XmlRpcValue v;
    if (fetch(name, XmlRpc::XmlRpcValue::TypeInt, &v))
      *value = static_cast<int>(v);
  }

  void readDouble(const std::string& name, double* value);
};

void ParamReader::readDouble(const std::string& name, double* value)
{
  XmlRpc::XmlRpcValue v;
  if (!get(name, &v))
    return;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt)
    *value = static_cast<int>(v);
  else if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble)
    *value = static_cast<double>(v);
  else
    throw BadParameter(name, "must be a number, got " + typeName(v.getType()));
  if (!std::isfinite(*value))
    throw BadParameter(name, "must be finite");
}

std::string unitsName(Units u) { return u == Units::kMm ? "mm" : "cm"; }

/// The name to read: `name`, or the deprecated `old_name` when only that is set (with a WARN line).
std::string chooseName(ros::NodeHandle& pnh, const std::string& name, const std::string& old_name)
{
  if (!pnh.hasParam(old_name))
    return name;
  if (pnh.hasParam(name))
  {
    ROS_WARN("%s: parameter ~%s is deprecated and ignored: ~%s is set and wins", ros::this_node::getName().c_str(),
             old_name.c_str(), name.c_str());
    return name;
  }
  ROS_WARN("%s: parameter ~%s is deprecated, use ~%s", ros::this_node::getName().c_str(), old_name.c_str(),
           name.c_str());
  return old_name;
}

std::string hex(uint8_t b)
{
  char s[8];
  std::snprintf(s, sizeof(s), "0x%02X", b);
  return s;
}
}  // namespace

LmsDriverParams readLmsDriverParams(ros::NodeHandle& pnh, std::vector<std::string>* names_read)
{
  LmsDriverParams p;
  LmsDriverConfig& config = p.config;
  ParamReader r{ pnh, names_read };
  p.port_param = chooseName(pnh, "serial_port", "port");
  p.baud_param = chooseName(pnh, "serial_baud", "baud");
  r.readString(p.port_param, &config.port);
  r.readInt(p.baud_param, &config.baud);
  r.readString("frame_id", &p.frame_id);
  r.readDouble("time_offset", &p.time_offset);
  r.readString("line_clock", &p.line_clock);
  if (p.line_clock != "wall" && p.line_clock != "ros")
    throw BadParameter("line_clock", "must be wall or ros, got '" + p.line_clock + "'");
  // A device latency is milliseconds; a second or more is a unit or sign mistake
  // that would stamp every scan far from its acquisition time.
  if (std::fabs(p.time_offset) >= 1.0)
    throw BadParameter("time_offset", "must be within (-1, 1) s, got " + std::to_string(p.time_offset));
  r.readInt("angle", &config.angle);
  r.readDouble("resolution", &config.resolution);
  std::string units = unitsName(config.units);
  r.readString("units", &units);
  r.readInt("address", &config.address);
  r.readDouble("diagnostic_tolerance", &p.diagnostic_tolerance);
  r.readInt("baud_attempts", &config.baud_attempts);

  if (p.frame_id.empty())
    throw BadParameter("frame_id", "must not be empty");
  if (units == "cm")
    config.units = Units::kCm;
  else if (units == "mm")
    config.units = Units::kMm;
  else
    throw BadParameter("units", "must be cm or mm, got '" + units + "'");
  const double tolerance = p.diagnostic_tolerance;
  if (!(tolerance >= 0.0 && tolerance < 1.0))
    throw BadParameter("diagnostic_tolerance", "must be in [0, 1), got " + std::to_string(tolerance));
  const std::string problem = LmsDriver::validate(config);
  if (!problem.empty())
  {
    // validate() names the setting; the parameter may carry another name.
    const std::size_t colon = problem.find(':');
    std::string field = problem.substr(0, colon);
    const std::string what = colon == std::string::npos ? problem : problem.substr(colon + 2);
    if (field == "port")
      field = p.port_param;
    else if (field == "baud")
      field = p.baud_param;
    throw BadParameter(field, what);
  }
  if (config.angle == 180 && rotationsPerScan(config.resolution) == 4 && config.baud != 500000)
    ROS_WARN_STREAM(
        "180 deg at 0.25 deg needs four consecutive rotations; below 500000 Bd the LMS drops "
        "rotations and few scans complete");
  return p;
}

LmsDriverRos::LmsDriverRos(ros::NodeHandle nh, ros::NodeHandle pnh)
  : params_(readLmsDriverParams(pnh))
  , config_(params_.config)
  , line_on_ros_time_(params_.line_clock == "ros")
  , nh_(nh)
  , pnh_(pnh)
  , updater_(nh, pnh)
  , stamp_clock_(ros::Time::isSimTime())
{
  expected_rate_ = expectedRate(config_.angle, config_.resolution, config_.baud);
  // The LMS sends whole scans only, so a slow link skips a whole number of rotations and
  // lands below the byte-rate bound; the band allows that but catches a halved rate.
  min_freq_ = expected_rate_ * (1.0 - params_.diagnostic_tolerance);
  max_freq_ = expected_rate_ * 1.1;

  hardware_id_ = "SICK LMS 2xx on " + config_.port;
  updater_.setHardwareID(hardware_id_);
  updater_.add("LMS 2xx status", this, &LmsDriverRos::statusTask);
  ros::Publisher pub = nh_.advertise<sensor_msgs::LaserScan>("scan", 10);
  scan_pub_.reset(new diagnostic_updater::DiagnosedPublisher<sensor_msgs::LaserScan>(
      pub, updater_, diagnostic_updater::FrequencyStatusParam(&min_freq_, &max_freq_, 0.0, 5),
      // A scan is stamped at its first byte; a 0.25 deg scan at 9600 Bd completes ~2 s later.
      diagnostic_updater::TimeStampStatusParam(-1.0, 2.5)));

  scan_template_.header.frame_id = params_.frame_id;
  scan_template_.range_min = config_.units == Units::kMm ? 0.001f : 0.01f;
  scan_template_.range_max = static_cast<float>(LmsDriver::rangeMax(config_.units));

  status_pub_ = pnh_.advertise<diagnostic_msgs::DiagnosticStatus>("status", 1, true);
  rate_pub_ = nh_.advertise<std_msgs::Float64>("scan_rate", 1, true);

  diag_timer_ = nh_.createTimer(ros::Duration(0.1), &LmsDriverRos::diagnosticsTimer, this);

  driver_.reset(new LmsDriver(config_, [this](const LmsScan& s) { scanCallback(s); }));
  driver_->start();
  ROS_INFO_STREAM("LMS 2xx driver on " << config_.port << " at " << config_.baud << " Bd, " << config_.angle
                                       << " deg / " << config_.resolution << " deg, " << unitsName(config_.units)
                                       << ", expected " << expected_rate_ << " Hz");
}

LmsDriverRos::~LmsDriverRos()
{
  diag_timer_.stop();
  if (driver_)
    driver_->stop();
}

void LmsDriverRos::scanCallback(const LmsScan& scan)
{
  // One clock per comparison: the first byte's age on the steady clock is converted to
  // ROS seconds (on sim time at the ROS clock's measured rate) before it meets ROS time.
  const ArrivalClock::Clock::time_point steady_now = ArrivalClock::Clock::now();
  const ros::Time now = ros::Time::now();
  const double steady_age = std::chrono::duration<double>(steady_now - scan.first_byte_time).count();
  computed_latency_ = steady_age;
  const double steady_s = std::chrono::duration<double>(steady_now.time_since_epoch()).count();
  double back = 0.0;
  const StampClock::Result result = stamp_clock_.stamp(steady_s, now.toSec(), steady_age, params_.time_offset, &back);
  double rate = 0.0;
  clock_rate_ = stamp_clock_.rate(&rate) ? rate : std::numeric_limits<double>::quiet_NaN();
  // An emulated line paced on ROS time carries its bytes rate times faster in steady
  // time: the next telegram's first byte is dated back at that speed.
  if (line_on_ros_time_ && ros::Time::isSimTime() && std::isfinite(clock_rate_.load()) && clock_rate_.load() > 0.0)
    driver_->setLineRate(clock_rate_.load());
  clock_jumps_ = stamp_clock_.jumps();
  if (result != StampClock::Result::kStamped)
  {
    ++unstamped_scans_;
    if (result == StampClock::Result::kNoClock)
      ROS_WARN_THROTTLE(5.0, "ROS time %.3f s cannot stamp a scan (waiting for /clock?); %lu scans dropped",
                        now.toSec(), static_cast<unsigned long>(unstamped_scans_.load()));
    else
      ROS_WARN_THROTTLE(5.0, "measuring the rate of /clock (%.1f s after it starts or jumps); %lu scans dropped",
                        StampClock::kMinBaseline, static_cast<unsigned long>(unstamped_scans_.load()));
    return;
  }
  // Implausible measured values (or a device error) must not steer anything: no scan,
  // so that consumers see the scanner fall silent and their staleness checks apply.
  if (statusHealth(scan.status) == DeviceHealth::kError)
  {
    ++withheld_scans_;
    return;
  }
  // A new message per scan: subscribers in the same nodelet manager receive this very object
  // without serialisation, so it cannot be reused for the next scan.
  auto msg = boost::make_shared<sensor_msgs::LaserScan>(scan_template_);
  msg->header.stamp = now - ros::Duration(back);
  msg->angle_min = static_cast<float>(scan.angle_min);
  msg->angle_increment = static_cast<float>(scan.angle_increment);
  msg->angle_max = static_cast<float>(scan.angle_min + scan.angle_increment * (scan.ranges.size() - 1));
  msg->scan_time = static_cast<float>(scan.scan_time);
  msg->time_increment = static_cast<float>(scan.time_increment);
  msg->range_max = static_cast<float>(scan.range_max);
  msg->ranges = scan.ranges;
  scan_pub_->publish(msg);
}

void LmsDriverRos::diagnosticsTimer(const ros::TimerEvent&)
{
  const LmsDriverStatus s = driver_->status();
  if (!s.type.empty())
  {
    // The type string is padded with a trailing space on the wire.
    const std::string type = s.type.substr(0, s.type.find_last_not_of(' ') + 1);
    const std::string id = "SICK " + type + " on " + config_.port;
    if (id != hardware_id_)
    {
      hardware_id_ = id;
      updater_.setHardwareID(hardware_id_);
    }
  }
  followBaud(s);
  updater_.update();
  publishStatus(s);
}

void LmsDriverRos::followBaud(const LmsDriverStatus& s)
{
  if (s.state != DriverState::kStreaming || s.baud == 0 || s.baud == rate_baud_)
    return;
  rate_baud_ = s.baud;
  expected_rate_ = expectedRate(config_.angle, config_.resolution, s.baud);
  min_freq_ = expected_rate_ * (1.0 - params_.diagnostic_tolerance);
  max_freq_ = expected_rate_ * 1.1;
  std_msgs::Float64 rate;
  rate.data = expected_rate_;
  rate_pub_.publish(rate);
  if (s.baud != config_.baud && !fallback_logged_)
  {
    fallback_logged_ = true;
    // The private namespace names the driver (a nodelet's, not its manager's).
    ROS_WARN("%s: %d Bd failed %d times; running at %d Bd (%.1f scans/s)", pnh_.getNamespace().c_str(), config_.baud,
             s.baud_switch_failures, s.baud, expected_rate_);
  }
}

void LmsDriverRos::publishStatus(const LmsDriverStatus& s)
{
  uint8_t level = 0;
  std::string summary;
  summarize(s, &level, &summary);
  const std::string key = std::to_string(level) + summary;
  const ros::WallTime now = ros::WallTime::now();
  if (key == status_sent_ && (now - status_sent_t_).toSec() < 1.0)
    return;
  diagnostic_msgs::DiagnosticStatus msg;
  msg.level = level;
  msg.name = ros::this_node::getName() + ": LMS 2xx status";
  msg.message = summary;
  msg.hardware_id = hardware_id_;
  auto add = [&msg](const std::string& k, const std::string& v)
  {
    diagnostic_msgs::KeyValue kv;
    kv.key = k;
    kv.value = v;
    msg.values.push_back(kv);
  };
  add("State", toString(s.state));
  add("Serial Baud", std::to_string(s.baud));
  add("Desired baud", std::to_string(config_.baud));
  add("Device status byte", s.status_valid ? hex(s.device_status) : std::string("unknown"));
  add("Pollution", s.status_valid && StatusByte::pollution(s.device_status) ? "True" : "False");
  add("Implausible values", s.status_valid && StatusByte::implausible(s.device_status) ? "True" : "False");
  add("Expected rate (Hz)", std::to_string(expected_rate_));
  add("Scans withheld (device error)", std::to_string(withheld_scans_.load()));
  status_pub_.publish(msg);
  status_sent_ = key;
  status_sent_t_ = now;
}

void LmsDriverRos::summarize(const LmsDriverStatus& s, uint8_t* level, std::string* summary) const
{
  using diagnostic_msgs::DiagnosticStatus;
  if (s.state != DriverState::kStreaming)
  {
    *level = DiagnosticStatus::ERROR;
    *summary = std::string(toString(s.state)) + ": " + (s.last_error.empty() ? "no device yet" : s.last_error);
    return;
  }
  const DeviceHealth health = s.status_valid ? statusHealth(s.device_status) : DeviceHealth::kOk;
  std::string text = health == DeviceHealth::kOk ? std::string() : statusSummary(s.device_status);
  *level = health == DeviceHealth::kError  ? DiagnosticStatus::ERROR
           : health == DeviceHealth::kWarn ? DiagnosticStatus::WARN
                                           : DiagnosticStatus::OK;
  if (health == DeviceHealth::kError)
    text += ": scans withheld";
  if (s.baud != 0 && s.baud != config_.baud)
  {
    // A fallback rate is a degraded scanner: fewer scans per metre travelled.
    std::ostringstream f;
    f << "running at " << s.baud << " Bd (" << std::fixed << std::setprecision(1)
      << expectedRate(config_.angle, config_.resolution, s.baud) << " scans/s), not " << config_.baud << " Bd ("
      << s.baud_switch_failures << " failed switches)";
    text += (text.empty() ? "" : "; ") + f.str();
    if (*level == DiagnosticStatus::OK)
      *level = DiagnosticStatus::WARN;
  }
  *summary = text.empty() ? std::string("streaming") : text;
}

void LmsDriverRos::statusTask(diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  const LmsDriverStatus s = driver_->status();
  uint8_t level = 0;
  std::string summary;
  summarize(s, &level, &summary);
  stat.summary(level, summary);
  stat.add("State", toString(s.state));
  // REP 138 keys first, then the driver's own.
  stat.add("Serial Port", config_.port);
  stat.add("Serial Baud", s.baud);
  stat.add("Vendor Name", "SICK");
  // The type string reads "LMS291;S05;V02.10 ": product, then options and firmware.
  stat.add("Product Name", s.type.empty() ? std::string("unknown") : s.type.substr(0, s.type.find(';')));
  stat.add("Firmware Version", s.software_version);
  stat.add("User Time Offset", params_.time_offset);
  const double latency = computed_latency_.load();
  stat.add("Computed Latency", std::isnan(latency) ? std::string("unknown") : std::to_string(latency));
  stat.add("Type", s.type);
  stat.add("Desired baud", config_.baud);
  std::ostringstream variant;
  variant << s.angle << " deg / " << s.resolution << " deg";
  stat.add("Variant", variant.str());
  stat.add("Units", unitsName(s.units));
  stat.add("Permanent baud", s.permanent_baud);
  stat.add("Device status byte", s.status_valid ? hex(s.device_status) : std::string("unknown"));
  stat.add("Pollution", s.status_valid && StatusByte::pollution(s.device_status));
  stat.add("Implausible values", s.status_valid && StatusByte::implausible(s.device_status));
  stat.add("Error level", s.status_valid ? static_cast<int>(StatusByte::errorLevel(s.device_status)) : -1);
  stat.add("Scans", s.scans);
  stat.add("Scans withheld (device error)", withheld_scans_.load());
  stat.add("Baud switch failures", s.baud_switch_failures);
  stat.add("Scans dropped unstamped (no ROS clock)", unstamped_scans_.load());
  const double rate = clock_rate_.load();
  stat.add("Clock rate (ROS s per s)", std::isnan(rate) ? std::string("unknown") : std::to_string(rate));
  stat.add("Clock jumps", clock_jumps_.load());
  stat.add("CRC errors", s.crc_errors);
  stat.add("NAKs", s.naks);
  stat.add("Resyncs", s.resyncs);
  stat.add("Bytes discarded", s.bytes_discarded);
  stat.add("Timeouts", s.timeouts);
  stat.add("Reconnects", s.reconnects);
  stat.add("Connection losses", s.connection_losses);
  stat.add("Expected rate (Hz)", expected_rate_);
  stat.add("Seconds since last scan", s.seconds_since_scan);
  stat.add("Last error", s.last_error);
}

}  // namespace sick_lms_driver
