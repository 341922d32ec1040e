/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "orchard_perception/row_detector_ros.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <geometry_msgs/TransformStamped.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>

namespace orchard_perception
{
BadParameter::BadParameter(const std::string& name, const std::string& problem)
  : std::invalid_argument("parameter ~" + name + ": " + problem), name_(name)
{
}

namespace
{
std::string num(double v)
{
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

// A real parameter's range: [lo, hi], or (lo, hi] when lo_open.
struct Range
{
  double lo;
  double hi;
  bool lo_open;
};

Range closed(double lo, double hi) { return { lo, hi, false }; }

// (0, hi].
Range positiveUpTo(double hi) { return { 0.0, hi, true }; }

// Reads ~parameters; a value of the wrong type or out of its range is a BadParameter.
class ParamReader
{
public:
  explicit ParamReader(const ros::NodeHandle& pnh) : pnh_(pnh) {}

  // ~name into *value, left at its default when unset.
  template <typename T>
  void get(const std::string& name, T* value) const
  {
    if (pnh_.hasParam(name) && !pnh_.getParam(name, *value))
      throw BadParameter(name, "wrong type");
  }

  // A real in its range.
  void real(const char* name, double* value, const Range& r) const
  {
    get(name, value);
    if (!std::isfinite(*value) || *value < r.lo || *value > r.hi || (r.lo_open && *value == r.lo))
      throw BadParameter(name, "must be in " + std::string(r.lo_open ? "(" : "[") + num(r.lo) + ", " + num(r.hi) +
                                   "], got " + num(*value));
  }

  // An integer in [lo, hi].
  void integer(const char* name, int* value, int lo, int hi) const
  {
    get(name, value);
    if (*value < lo || *value > hi)
      throw BadParameter(
          name, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(*value));
  }

private:
  const ros::NodeHandle& pnh_;
};

// A real ~parameter: the field it sets and its range.
struct RealParam
{
  const char* name;
  double* value;
  Range range;
};

// An integer ~parameter and its range [lo, hi].
struct IntParam
{
  const char* name;
  int* value;
  int lo;
  int hi;
};

// The vehicle's reach for the obstacle corridor, from the tractor model the
// launch file loads under ~vehicle (tractor.yaml's layout); none without it.
void readVehicle(const ParamReader& p, const ros::NodeHandle& pnh, CorridorConfig* c)
{
  if (!pnh.hasParam("vehicle"))
    return;
  const char* keys[] = { "vehicle/tractor/footprint/front", "vehicle/tractor/footprint/half_width",
                         "vehicle/tractor/wheelbase", "vehicle/tractor/max_steering_angle_deg" };
  for (const char* k : keys)
    if (!pnh.hasParam(k))
      throw BadParameter(k, "required when ~vehicle is given");
  double wheelbase = 0.0;
  double steer_deg = 0.0;
  p.real(keys[0], &c->vehicle_front, closed(-50.0, 50.0));
  p.real(keys[1], &c->vehicle_half_width, positiveUpTo(10.0));
  p.real(keys[2], &wheelbase, positiveUpTo(20.0));
  p.real(keys[3], &steer_deg, Range{ 0.0, 89.0, true });
  c->vehicle_turn_radius = wheelbase / std::tan(steer_deg * M_PI / 180.0);
}

}  // namespace

RowDetectorConfig RowDetectorRos::readConfig(const ros::NodeHandle& pnh)
{
  const ParamReader p(pnh);
  RowDetectorConfig c;
  std::string method = "grid_hough";
  p.get("method", &method);
  if (!parseHoughMethod(method, &c.finder.method))
    throw BadParameter("method", "must be grid_hough or polar_hough, got '" + method + "'");

  GridConfig& g = c.finder.grid;
  LineFinderConfig& f = c.finder;
  RefineConfig& rf = c.refine;
  double half_width = 5.0;
  g.x_max = 12.0;
  // Read in this order; the first bad one is reported.
  const RealParam reals[] = {
    { "cell_size", &g.cell_size, closed(0.01, 1.0) },
    { "grid_x_min", &g.x_min, closed(-50.0, 50.0) },
    { "grid_x_max", &g.x_max, closed(-50.0, 80.0) },
    { "grid_half_width", &half_width, closed(0.5, 50.0) },
    { "max_heading_error", &f.direction_range, closed(0.01, M_PI_2) },
    { "theta_resolution", &f.theta_resolution, closed(1e-4, 0.2) },
    { "nms_offset", &f.nms_offset, closed(0.0, 10.0) },
    { "nms_angle", &f.nms_angle, closed(0.0, M_PI_2) },
    { "refine_initial_gate", &rf.initial_gate, positiveUpTo(5.0) },
    { "refine_min_gate", &rf.min_gate, positiveUpTo(5.0) },
    { "refine_gate_sigmas", &rf.gate_sigmas, positiveUpTo(100.0) },
    { "surface_offset", &rf.surface_offset, closed(0.0, 1.0) },
    { "min_row_width", &c.min_row_width, positiveUpTo(50.0) },
    { "max_row_width", &c.max_row_width, positiveUpTo(100.0) },
    { "expected_row_width", &c.expected_row_width, closed(0.0, 100.0) },
    { "row_width_tolerance", &c.row_width_tolerance, positiveUpTo(10.0) },
    { "row_width_alpha", &c.row_width_alpha, positiveUpTo(1.0) },
    { "max_parallel_error", &c.max_parallel_error, positiveUpTo(M_PI_2) },
    { "min_row_distance", &c.min_row_distance, closed(0.0, 10.0) },
    { "confidence_votes", &c.confidence_votes, positiveUpTo(100000.0) },
    { "rho_resolution", &f.rho_resolution, closed(0.0, 2.0) },
    { "support_bin", &c.support_bin, closed(0.05, 10.0) },
    { "row_min_extent", &c.row_min_extent, closed(0.0, 50.0) },
    { "end_of_row_margin", &c.end_of_row_margin, closed(0.0, 50.0) },
    { "corridor_margin", &c.corridor_margin, closed(0.0, 10.0) },
    { "corridor_margin_rms", &c.corridor_margin_rms, closed(0.0, 10.0) },
    { "obstacle_cluster_radius", &c.obstacle_cluster_radius, positiveUpTo(10.0) },
    { "obstacle_min_width", &c.obstacle_min_width, closed(0.0, 10.0) },
    { "unknown_min_depth", &c.unknown_min_depth, closed(0.0, 100.0) },
    { "consistency_offset", &c.consistency_offset, positiveUpTo(10.0) },
    { "consistency_angle", &c.consistency_angle, positiveUpTo(M_PI_2) },
    { "consistency_offset_rate", &c.consistency_offset_rate, closed(0.0, 100.0) },
    { "consistency_angle_rate", &c.consistency_angle_rate, closed(0.0, 100.0) },
    { "consistency_max_age", &c.consistency_max_age, positiveUpTo(3600.0) },
    { "consistency_min_confidence", &c.consistency_min_confidence, closed(0.0, 1.0) },
  };
  const IntParam ints[] = {
    { "hough_threshold", &f.threshold, 2, 100000 },
    { "max_lines", &f.max_lines, 2, 100 },
    { "refine_iterations", &rf.iterations, 1, 50 },
    { "relearn_after", &c.relearn_after, 1, 1000000 },
    { "single_row_min_votes", &c.single_row_min_votes, 2, 100000 },
    { "single_row_min_support", &c.single_row_min_support, 1, 1000 },
    { "obstacle_min_points", &c.obstacle_min_points, 1, 1000 },
    { "consistency_reject_limit", &c.consistency_reject_limit, 0, 1000 },
  };
  for (const RealParam& r : reals)
    p.real(r.name, r.value, r.range);
  for (const IntParam& i : ints)
    p.integer(i.name, i.value, i.lo, i.hi);

  readVehicle(p, pnh, &c);

  // Rules between parameters.
  if (g.x_max <= g.x_min)
    throw BadParameter("grid_x_max", "must be > ~grid_x_min");
  g.y_min = -half_width;
  g.y_max = half_width;
  if (!g.validate().empty())
    throw BadParameter("cell_size", g.validate());
  if (rf.min_gate > rf.initial_gate)
    throw BadParameter("refine_min_gate", "must be <= ~refine_initial_gate");
  if (c.max_row_width <= c.min_row_width)
    throw BadParameter("max_row_width", "must be > ~min_row_width");
  if (c.expected_row_width != 0.0 && (c.expected_row_width < c.min_row_width || c.expected_row_width > c.max_row_width))
    throw BadParameter("expected_row_width", "must be 0 (unknown) or within [~min_row_width, ~max_row_width]");
  // The ranges above imply the core's own rules; should one still fail, it
  // names the configuration field.
  const std::string e = c.validate();
  if (!e.empty())
    throw BadParameter(e.substr(0, e.find(' ')), e.substr(e.find(' ') + 1));
  return c;
}

GroundConfig RowDetectorRos::readGroundConfig(const ros::NodeHandle& pnh)
{
  const ParamReader p(pnh);
  GroundConfig g;
  const RealParam reals[] = {
    { "ground_clearance", &g.ground_clearance, closed(0.0, 5.0) },
    { "ground_angle_tolerance", &g.ground_angle_tolerance, closed(0.0, 0.2) },
    { "ground_min_range", &g.ground_min_range, closed(0.0, 100.0) },
    { "ground_time_constant", &g.ground_time_constant, positiveUpTo(600.0) },
  };
  for (const RealParam& r : reals)
    p.real(r.name, r.value, r.range);
  return g;
}

RowDetectorRos::RowDetectorRos(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh), updater_(nh, pnh)
{
  const RowDetectorConfig config = readConfig(pnh_);
  const GroundConfig ground = readGroundConfig(pnh_);
  method_name_ = houghMethodName(config.finder.method);
  const ParamReader p(pnh_);
  reference_frame_ = "base_link";
  p.get("reference_frame", &reference_frame_);
  if (reference_frame_.empty())
    throw BadParameter("reference_frame", "must not be empty");
  const RealParam reals[] = {
    { "tf_recheck_period", &tf_recheck_period_, positiveUpTo(3600.0) },
    { "marker_lifetime", &marker_lifetime_, positiveUpTo(60.0) },
    { "marker_length", &marker_length_, positiveUpTo(100.0) },
    { "min_rate", &min_rate_, positiveUpTo(1000.0) },
    { "max_rate", &max_rate_, positiveUpTo(10000.0) },
    { "imu_timeout", &imu_timeout_, positiveUpTo(10.0) },
  };
  for (const RealParam& r : reals)
    p.real(r.name, r.value, r.range);
  if (max_rate_ < min_rate_)
    throw BadParameter("max_rate", "must be >= ~min_rate");
  p.get("use_imu", &use_imu_);

  detector_ = std::make_unique<RowDetector>(config);
  ground_ = std::make_unique<GroundProjection>(ground);
  tf_listener_ = std::make_unique<tf2_ros::TransformListener>(tf_buffer_, nh_);

  // Messages are built once; each scan only overwrites their fields.
  markers_.markers.resize(4);
  const char* ns[4] = { "rows", "rows", "course", "text" };
  const int ids[4] = { 0, 1, 0, 0 };
  for (int i = 0; i < 4; ++i)
  {
    visualization_msgs::Marker& m = markers_.markers[static_cast<std::size_t>(i)];
    m.ns = ns[i];
    m.id = ids[i];
    m.type = i < 3 ? visualization_msgs::Marker::LINE_STRIP : visualization_msgs::Marker::TEXT_VIEW_FACING;
    m.pose.orientation.w = 1.0;
    m.lifetime = ros::Duration(marker_lifetime_);
    m.scale.x = i < 2 ? 0.08 : 0.05;
    m.scale.z = 0.3;
    m.color.a = 1.0;
    m.points.resize(i < 3 ? 2 : 0);
    m.text.reserve(sizeof(text_buf_));
  }
  markers_.markers[0].color.r = 0.1f;
  markers_.markers[0].color.g = 0.4f;
  markers_.markers[0].color.b = 1.0f;
  markers_.markers[1].color = markers_.markers[0].color;
  markers_.markers[2].color.g = 1.0f;
  markers_.markers[3].color.r = markers_.markers[3].color.g = markers_.markers[3].color.b = 1.0f;
  grid_image_.encoding = sensor_msgs::image_encodings::MONO8;
  last_failure_.reserve(64);

  updater_.setHardwareID("none");
  freq_ = std::make_unique<diagnostic_updater::FrequencyStatus>(
      diagnostic_updater::FrequencyStatusParam(&min_rate_, &max_rate_, 0.1, 10));
  updater_.add(*freq_);
  updater_.add("Row detector", this, &RowDetectorRos::diagnose);
  diag_timer_ = nh_.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent&) { updater_.update(); });

  estimate_pub_ = nh_.advertise<orchard_msgs::RowEstimate>("row_estimate", 10);
  marker_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("row_markers", 2);
  grid_pub_ = nh_.advertise<sensor_msgs::Image>("row_grid", 1);
  scan_sub_ = nh_.subscribe("scan", 5, &RowDetectorRos::scanCb, this);
  if (use_imu_)
    imu_sub_ = nh_.subscribe("imu/data", 20, &RowDetectorRos::imuCb, this);
}

void RowDetectorRos::imuCb(const sensor_msgs::Imu::ConstPtr& msg)
{
  // REP 145: orientation_covariance[0] == -1 means no orientation estimate.
  if (msg->orientation_covariance[0] == -1.0)
  {
    ++imu_without_orientation_;
    return;
  }
  const tf2::Quaternion q(msg->orientation.x, msg->orientation.y, msg->orientation.z, msg->orientation.w);
  if (!(q.length2() > 0.5))
  {
    ++imu_without_orientation_;
    return;
  }
  // An IMU mounted turned on the chassis (another frame): its orientation
  // is rotated into the reference frame's through the static tf between
  // them, or roll and pitch would be swapped or negated.
  const std::string& f = msg->header.frame_id;
  const std::string frame = !f.empty() && f[0] == '/' ? f.substr(1) : f;
  tf2::Quaternion chassis = q.normalized();
  if (!frame.empty() && frame != reference_frame_)
  {
    if (!lookupImuMount(frame))
    {
      ++imu_no_tf_;
      ROS_WARN_THROTTLE(10.0, "row_detector: no tf from imu/data's frame %s to %s: readings not used", f.c_str(),
                        reference_frame_.c_str());
      return;
    }
    // world <- imu, times imu <- reference: the reference frame's attitude
    chassis = chassis * imu_in_ref_.inverse();
  }
  double roll, pitch, yaw;
  tf2::Matrix3x3(chassis).getRPY(roll, pitch, yaw);
  const double stamp = msg->header.stamp.toSec();
  // A reading older than the newest (a clock reset) starts the history afresh.
  if (imu_count_ > 0 && stamp < imu_ring_[static_cast<std::size_t>((imu_next_ + kImuRing - 1) % kImuRing)].stamp)
    imu_count_ = imu_next_ = 0;
  imu_ring_[static_cast<std::size_t>(imu_next_)] = { stamp, roll, pitch, yaw };
  imu_next_ = (imu_next_ + 1) % kImuRing;
  imu_count_ = std::min(imu_count_ + 1, kImuRing);
  imu_seen_ = true;
  ground_->addAttitude(roll, pitch, yaw, stamp);
}

bool RowDetectorRos::attitudeAt(double stamp, double* roll, double* pitch, double* yaw) const
{
  if (imu_count_ == 0)
    return false;
  const int first = (imu_next_ + kImuRing - imu_count_) % kImuRing;
  auto at = [&](int k) -> const ImuSample& { return imu_ring_[static_cast<std::size_t>((first + k) % kImuRing)]; };
  const ImuSample& oldest = at(0);
  const ImuSample& newest = at(imu_count_ - 1);
  const ImuSample* use = nullptr;
  if (stamp >= newest.stamp)
    use = &newest;
  else if (stamp <= oldest.stamp)
    use = &oldest;
  if (use != nullptr)
  {
    if (std::fabs(stamp - use->stamp) > imu_timeout_)
      return false;
    *roll = use->roll;
    *pitch = use->pitch;
    *yaw = use->yaw;
    return true;
  }
  // Between two readings: linear, the yaw along the shorter way round.
  int k = imu_count_ - 1;
  while (k > 0 && at(k - 1).stamp > stamp)
    --k;
  const ImuSample& a = at(k - 1);
  const ImuSample& b = at(k);
  if (b.stamp - a.stamp > imu_timeout_)
    return false;
  const double w = b.stamp > a.stamp ? (stamp - a.stamp) / (b.stamp - a.stamp) : 1.0;
  *roll = a.roll + w * (b.roll - a.roll);
  *pitch = a.pitch + w * (b.pitch - a.pitch);
  *yaw = a.yaw + w * std::remainder(b.yaw - a.yaw, 2.0 * M_PI);
  return true;
}

bool RowDetectorRos::lookupImuMount(const std::string& frame)
{
  if (frame == imu_frame_ && imu_mount_ok_)
    return true;
  const ros::Time now = ros::Time::now();
  // A failed lookup is retried after a while (the tf may not be out yet),
  // never on every reading.
  if (frame == imu_frame_ && (now - imu_mount_checked_).toSec() < kImuMountRetry && now >= imu_mount_checked_)
    return false;
  imu_frame_ = frame;
  imu_mount_checked_ = now;
  try
  {
    // The mount is static: the latest transform is the one.
    const geometry_msgs::TransformStamped t = tf_buffer_.lookupTransform(reference_frame_, frame, ros::Time(0));
    imu_in_ref_ =
        tf2::Quaternion(t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w)
            .normalized();
    imu_mount_ok_ = true;
  }
  catch (const tf2::TransformException&)
  {
    imu_mount_ok_ = false;
  }
  return imu_mount_ok_;
}

const RowDetectorRos::Mount* RowDetectorRos::lookupMount(const std::string& frame)
{
  const ros::Time now = ros::Time::now();
  auto it = mounts_.find(frame);
  if (it != mounts_.end() && it->second.ok && (now - it->second.checked).toSec() < tf_recheck_period_ &&
      now >= it->second.checked)
    return &it->second;
  if (it == mounts_.end())
    it = mounts_.emplace(frame, Mount()).first;
  Mount& m = it->second;
  try
  {
    // The mount is static: the latest transform is the one.
    const geometry_msgs::TransformStamped t = tf_buffer_.lookupTransform(reference_frame_, frame, ros::Time(0));
    const tf2::Quaternion q(t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z,
                            t.transform.rotation.w);
    // The full pose: a tilted mount is projected onto the ground plane too.
    const tf2::Matrix3x3 r(q);
    m.pose.t = { { t.transform.translation.x, t.transform.translation.y, t.transform.translation.z } };
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        m.pose.r[static_cast<std::size_t>(3 * i + j)] = r[i][j];
    m.ok = true;
    m.checked = now;
    tf_error_.clear();
  }
  catch (const tf2::TransformException& e)
  {
    ++tf_failures_;
    tf_error_ = e.what();
    // A mount seen before stays usable: it is static, tf only went quiet.
    if (!m.ok)
    {
      ROS_WARN_THROTTLE(5.0, "row_detector: no transform %s <- %s yet: %s", reference_frame_.c_str(), frame.c_str(),
                        e.what());
      return nullptr;
    }
    m.checked = now;
  }
  return &m;
}

void RowDetectorRos::scanCb(const sensor_msgs::LaserScan::ConstPtr& msg)
{
  ++scans_;
  if (msg->ranges.empty() || !std::isfinite(msg->angle_increment) || msg->angle_increment == 0.0f ||
      !std::isfinite(msg->angle_min))
  {
    // Corrupt input: counted, skipped.
    ++corrupt_;
    last_failure_.assign("corrupt scan (no ranges or bad angles)");
    ROS_WARN_THROTTLE(5.0, "row_detector: skipping corrupt scan (%zu ranges, angle_increment %g)", msg->ranges.size(),
                      static_cast<double>(msg->angle_increment));
    return;
  }
  const Mount* mount = lookupMount(msg->header.frame_id);
  if (mount == nullptr)
  {
    last_failure_.assign("no tf from the scan frame to the reference frame");
    return;
  }

  ScanView view;
  view.ranges = msg->ranges.data();
  view.count = msg->ranges.size();
  view.angle_min = msg->angle_min;
  view.angle_increment = msg->angle_increment;
  view.range_min = msg->range_min;
  view.range_max = msg->range_max > 0.0f ? msg->range_max : std::numeric_limits<double>::infinity();
  // The attitude at the scan's stamp, interpolated between the IMU readings
  // around it (or the nearest within ~imu_timeout); else the scan is level.
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  const bool with_imu = use_imu_ && attitudeAt(msg->header.stamp.toSec(), &roll, &pitch, &yaw);
  if (with_imu)
    ++scans_with_imu_;
  else if (imu_seen_)
    ++scans_imu_stale_;
  last_scan_with_imu_ = with_imu;
  Pose2D laser;
  const ScanView projected = ground_->project(view, mount->pose, with_imu, roll, pitch, yaw, &laser);
  last_ground_returns_ = ground_->groundReturns();
  const RowEstimateResult& r = detector_->detect(projected, laser, msg->header.stamp.toSec());

  orchard_msgs::RowEstimate& e = estimate_msg_;
  e.header.stamp = msg->header.stamp;
  e.header.frame_id = reference_frame_;
  e.header.seq = msg->header.seq;
  e.valid = r.valid;
  e.left_valid = r.left_valid;
  e.right_valid = r.right_valid;
  e.lateral_error = r.lateral_error;
  e.heading_error = r.heading_error;
  e.left_distance = r.left_distance;
  e.right_distance = r.right_distance;
  e.left_angle = r.left_angle;
  e.right_angle = r.right_angle;
  e.row_width = r.row_width;
  e.confidence = r.confidence;
  e.end_of_row_distance = r.end_of_row_distance;
  e.obstacle_distance = r.obstacle_distance;
  e.unknown_distance = r.unknown_distance;
  estimate_pub_.publish(e);
  ++published_;
  freq_->tick();

  const bool unknown = r.valid && r.unknown_beams > 0;
  recent_valid_[static_cast<std::size_t>(recent_pos_)] = r.valid;
  recent_unknown_[static_cast<std::size_t>(recent_pos_)] = unknown;
  recent_pos_ = (recent_pos_ + 1) % kWindow;
  recent_count_ = std::min(recent_count_ + 1, kWindow);
  if (!r.valid)
    last_failure_.assign(r.failure);
  if (unknown)
  {
    ++unknown_scans_;
    last_unknown_beams_ = r.unknown_beams;
    last_unknown_distance_ = r.unknown_distance;
  }

  if (marker_pub_.getNumSubscribers() > 0)
    publishMarkers(r, e.header);
  if (grid_pub_.getNumSubscribers() > 0)
  {
    grid_image_.header = e.header;
    grid_image_.image = detector_->lineFinder().rasterizer().grid();
    grid_image_.toImageMsg(grid_msg_);
    grid_pub_.publish(grid_msg_);
  }
}

void RowDetectorRos::setLineMarker(visualization_msgs::Marker* m, const Line& l, bool show, double length)
{
  m->action = show ? visualization_msgs::Marker::ADD : visualization_msgs::Marker::DELETE;
  if (!show)
    return;
  const double dx = std::cos(l.angle);
  const double dy = std::sin(l.angle);
  const double fx = -dy * l.offset;
  const double fy = dx * l.offset;
  m->points[0].x = fx;
  m->points[0].y = fy;
  m->points[1].x = fx + length * dx;
  m->points[1].y = fy + length * dy;
}

void RowDetectorRos::publishMarkers(const RowEstimateResult& r, const std_msgs::Header& header)
{
  for (visualization_msgs::Marker& m : markers_.markers)
    m.header = header;
  const double length = std::isfinite(r.end_of_row_distance) ? r.end_of_row_distance : marker_length_;
  setLineMarker(&markers_.markers[0], r.left_line, r.left_valid, length);
  setLineMarker(&markers_.markers[1], r.right_line, r.right_valid, length);
  setLineMarker(&markers_.markers[2], r.centre_line, r.valid, length);
  visualization_msgs::Marker& t = markers_.markers[3];
  t.action = visualization_msgs::Marker::ADD;
  t.pose.position.x = 1.0;
  t.pose.position.y = r.valid ? r.lateral_error : 0.0;
  t.pose.position.z = 1.0;
  if (r.valid)
    std::snprintf(text_buf_.data(), text_buf_.size(), "lat %+.3f m  head %+.1f deg  w %.2f m  conf %.2f",
                  r.lateral_error, r.heading_error * 180.0 / M_PI, r.row_width, r.confidence);
  else
    std::snprintf(text_buf_.data(), text_buf_.size(), "no estimate: %s", r.failure.c_str());
  t.text.assign(text_buf_.data());
  marker_pub_.publish(markers_);
}

void RowDetectorRos::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  int valid = 0;
  int unknown = 0;
  for (int i = 0; i < recent_count_; ++i)
  {
    valid += recent_valid_[static_cast<std::size_t>(i)] ? 1 : 0;
    unknown += recent_unknown_[static_cast<std::size_t>(i)] ? 1 : 0;
  }
  const double share = recent_count_ > 0 ? static_cast<double>(valid) / recent_count_ : 0.0;
  const double unknown_share = recent_count_ > 0 ? static_cast<double>(unknown) / recent_count_ : 0.0;
  if (!tf_error_.empty() && published_ == 0)
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "no tf for the laser mount");
  else if (scans_ == 0)
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "no scans received");
  else if (recent_count_ == 0)
    stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "no estimates published");
  else if (share < 0.5)
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "rows found in less than half of the scans");
  else if (unknown_share >= 0.5)
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "lane corridor unreadable in half of the scans or more");
  else
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "rows found");
  // An IMU seen once and now quiet: the scans are taken as level (as without one).
  if (use_imu_ && imu_seen_ && !last_scan_with_imu_ && scans_ > 0)
    stat.mergeSummary(diagnostic_msgs::DiagnosticStatus::WARN, "IMU stale: scans taken as level");
  stat.add("Method", method_name_);
  stat.add("Reference frame", reference_frame_);
  stat.add("Scans received", scans_);
  stat.add("Estimates published", published_);
  stat.addf("Valid share (last scans)", "%.2f", share);
  stat.add("Corrupt scans skipped", corrupt_);
  stat.add("tf lookup failures", tf_failures_);
  stat.add("Last tf error", tf_error_);
  stat.add("Last failure reason", last_failure_);
  stat.addf("Learned row width (m)", "%.3f", detector_->learnedRowWidth());
  stat.addf("Unknown corridor share (last scans)", "%.2f", unknown_share);
  stat.add("Scans with an unknown corridor", unknown_scans_);
  stat.add("Last unknown corridor: unreadable beams", last_unknown_beams_);
  stat.addf("Last unknown corridor: from (m)", "%.2f", last_unknown_distance_);
  const char* imu = !use_imu_             ? "off (~use_imu false)"
                    : !imu_seen_          ? "none received"
                    : last_scan_with_imu_ ? "in use"
                                          : "stale";
  stat.add("IMU", imu);
  stat.add("Scans projected with the IMU", scans_with_imu_);
  stat.add("Scans with a stale IMU", scans_imu_stale_);
  stat.add("IMU readings without orientation", imu_without_orientation_);
  stat.add("IMU readings without tf to the reference frame", imu_no_tf_);
  stat.add("Ground returns taken out (last scan)", last_ground_returns_);
  stat.addf("Ground plane roll, pitch (deg)", "%.2f, %.2f", ground_->groundRoll() * 180.0 / M_PI,
            ground_->groundPitch() * 180.0 / M_PI);
}

}  // namespace orchard_perception
