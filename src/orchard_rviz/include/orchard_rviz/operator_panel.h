// Copyright (c) 2026, orchard_nav maintainers
// SPDX-License-Identifier: BSD-3-Clause
//
// orchard_rviz/OperatorPanel: the operator's rviz panel for the row
// controller. Shows row_controller/state, row_estimate_filtered and
// drive_block/feedback; its buttons call row_controller/{arm,pause,resume,stop}
// (std_srvs/Trigger) and its speed goes to row_controller/set_parameters
// (dynamic_reconfigure). Texts and enablement come from panel_model.h.
#pragma once

#ifndef Q_MOC_RUN
#include <ros/ros.h>
#include <rviz/panel.h>

#include <dynamic_reconfigure/ConfigDescription.h>
#include <dynamic_reconfigure/Config.h>
#include <orchard_msgs/ControllerState.h>
#include <orchard_msgs/DriveBlockActionFeedback.h>
#include <orchard_msgs/RowEstimate.h>

#include <chrono>
#include <deque>
#include <memory>
#include <mutex>
#include <string>

#include "orchard_rviz/panel_model.h"
#endif

class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QTimer;

namespace orchard_rviz
{
class OperatorPanel : public rviz::Panel
{
  Q_OBJECT
public:
  explicit OperatorPanel(QWidget* parent = nullptr);
  ~OperatorPanel() override;

  /// Subscribes to the stack's topics (rviz calls it once the panel is placed).
  void onInitialize() override;

  /// The buttons' current enablement (as shown).
  ButtonEnablement buttons() const { return buttons_; }
  /// The newest controller state copied from row_controller/state.
  const ControllerView& controller() const { return controller_; }
  /// The status line: the answer to the last operator call.
  std::string status() const;

public Q_SLOTS:
  /// Calls row_controller/arm (in a worker thread; the answer shows in the status line).
  void onArm();
  /// Calls row_controller/pause.
  void onPause();
  /// Calls row_controller/resume.
  void onResume();
  /// Calls row_controller/stop (zero at once and disarm).
  void onStop();
  /// Sends the speed box's value (m/s) as row_controller's `speed` (dynamic_reconfigure).
  void onSetSpeed();
  /// Puts speed_mps (m/s) into the speed box and sends it.
  void setSpeed(double speed_mps);

private Q_SLOTS:
  /// 10 Hz: the answers of finished calls, liveness, and the labels.
  void refresh();

private:
  /// Answers of service calls made in worker threads, collected by refresh().
  /// Shared with the threads, so that a call outliving the panel writes into
  /// it and not into a destroyed panel.
  struct Mailbox
  {
    std::mutex mutex;
    std::deque<std::string> lines;
  };

  void trigger(const std::string& name);
  void stateCb(const orchard_msgs::ControllerState::ConstPtr& msg);
  void estimateCb(const orchard_msgs::RowEstimate::ConstPtr& msg);
  void feedbackCb(const orchard_msgs::DriveBlockActionFeedback::ConstPtr& msg);
  void descriptionCb(const dynamic_reconfigure::ConfigDescription::ConstPtr& msg);
  void updatesCb(const dynamic_reconfigure::Config::ConstPtr& msg);
  void setStatus(const std::string& line);

  ros::NodeHandle nh_;
  ros::Subscriber state_sub_, estimate_sub_, feedback_sub_, description_sub_, updates_sub_;
  std::shared_ptr<Mailbox> mailbox_;

  ControllerView controller_;
  EstimateView estimate_;
  LaneView lane_;
  ButtonEnablement buttons_;
  std::chrono::steady_clock::time_point state_arrival_;
  double min_speed_ = 0.0;                                       // m/s
  double max_speed_ = std::numeric_limits<double>::quiet_NaN();  // m/s, from the description
  bool speed_known_ = false;
  std::string status_line_;

  QLabel *state_, *reason_, *latched_, *lane_label_, *speed_label_, *estimate_label_, *status_;
  QPushButton *arm_button_, *pause_button_, *resume_button_, *stop_button_, *speed_button_;
  QDoubleSpinBox* speed_box_;
  QTimer* timer_;
};

}  // namespace orchard_rviz
