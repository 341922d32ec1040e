// Copyright (c) 2026, orchard_nav maintainers
// SPDX-License-Identifier: BSD-3-Clause
#include "orchard_rviz/operator_panel.h"

#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QTimer>
#include <QVBoxLayout>

#include <dynamic_reconfigure/Reconfigure.h>
#include <pluginlib/class_list_macros.hpp>
#include <std_srvs/Trigger.h>

#include <cmath>
#include <thread>

namespace orchard_rviz
{
namespace
{
QLabel* valueLabel(QWidget* parent)
{
  auto* l = new QLabel("-", parent);
  // one line that never widens the dock: long texts are elided (setElided)
  l->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  l->setTextInteractionFlags(Qt::TextSelectableByMouse);
  return l;
}

/// Shows text in l, elided to its width; the whole text is its tooltip.
void setElided(QLabel* l, const std::string& text)
{
  const QString full = QString::fromStdString(text);
  l->setText(l->fontMetrics().elidedText(full, Qt::ElideRight, l->width()));
  l->setToolTip(full);
}

QPushButton* button(const QString& text, const QString& name, const QString& tip, QWidget* parent)
{
  auto* b = new QPushButton(text, parent);
  b->setObjectName(name);
  b->setToolTip(tip);
  // the four share the dock's width instead of widening it
  b->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
  b->setMinimumWidth(50);
  return b;
}
}  // namespace

OperatorPanel::OperatorPanel(QWidget* parent)
  : rviz::Panel(parent), mailbox_(std::make_shared<Mailbox>()), state_arrival_(std::chrono::steady_clock::now())
{
  auto* form = new QFormLayout;
  form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
  // one line each, so that the panel leaves room in the dock for the others
  form->addRow("State", state_ = valueLabel(this));
  form->addRow("Reason", reason_ = valueLabel(this));
  form->addRow("Latched", latched_ = valueLabel(this));
  form->addRow("Lane", lane_label_ = valueLabel(this));
  form->addRow("Speed", speed_label_ = valueLabel(this));
  form->addRow("Estimate", estimate_label_ = valueLabel(this));

  arm_button_ = button("Arm", "arm", "row_controller/arm: the go-ahead", this);
  pause_button_ = button("Pause", "pause", "row_controller/pause: brake and stand", this);
  resume_button_ = button("Resume", "resume", "row_controller/resume: clear the latched stop or the pause", this);
  stop_button_ = button("Stop", "stop", "row_controller/stop: zero at once and disarm", this);
  // the colours tell Arm and Stop apart at a glance (and only while enabled);
  // with a border of its own Qt paints the flat colour itself, not the style's shade of it
  setStyleSheet(
      "QPushButton#arm:enabled, QPushButton#stop:enabled { color: white; border-radius: 3px; padding: 4px; }"
      "QPushButton#arm:enabled { background-color: rgb(0, 150, 136); border: 1px solid rgb(0, 105, 95); }"
      "QPushButton#stop:enabled { background-color: rgb(198, 40, 40); border: 1px solid rgb(140, 20, 20); }");
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(arm_button_);
  buttons->addWidget(pause_button_);
  buttons->addWidget(resume_button_);
  buttons->addWidget(stop_button_);

  speed_box_ = new QDoubleSpinBox(this);
  speed_box_->setObjectName("speed");
  speed_box_->setDecimals(2);
  speed_box_->setSingleStep(0.05);
  speed_box_->setRange(0.0, 10.0);  // narrowed by row_controller/parameter_descriptions
  speed_box_->setSuffix(" m/s");
  speed_button_ = button("Set speed", "set_speed", "row_controller/set_parameters: speed", this);
  speed_button_->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Fixed);
  speed_box_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Fixed);
  speed_box_->setMinimumWidth(80);
  auto* speed_row = new QHBoxLayout;
  speed_row->addWidget(speed_box_, 1);
  speed_row->addWidget(speed_button_);

  status_ = valueLabel(this);
  setElided(status_, "");

  auto* top = new QVBoxLayout;
  top->addLayout(form);
  top->addLayout(buttons);
  top->addLayout(speed_row);
  top->addWidget(status_);
  top->addStretch(1);
  setLayout(top);

  connect(arm_button_, &QPushButton::clicked, this, &OperatorPanel::onArm);
  connect(pause_button_, &QPushButton::clicked, this, &OperatorPanel::onPause);
  connect(resume_button_, &QPushButton::clicked, this, &OperatorPanel::onResume);
  connect(stop_button_, &QPushButton::clicked, this, &OperatorPanel::onStop);
  connect(speed_button_, &QPushButton::clicked, this, &OperatorPanel::onSetSpeed);

  timer_ = new QTimer(this);
  connect(timer_, &QTimer::timeout, this, &OperatorPanel::refresh);
  refresh();
}

OperatorPanel::~OperatorPanel() = default;

void OperatorPanel::onInitialize()
{
  // callbacks run on rviz's thread (it spins the global queue in its update loop)
  state_sub_ = nh_.subscribe("row_controller/state", 10, &OperatorPanel::stateCb, this);
  estimate_sub_ = nh_.subscribe("row_estimate_filtered", 1, &OperatorPanel::estimateCb, this);
  feedback_sub_ = nh_.subscribe("drive_block/feedback", 5, &OperatorPanel::feedbackCb, this);
  description_sub_ = nh_.subscribe("row_controller/parameter_descriptions", 1, &OperatorPanel::descriptionCb, this);
  updates_sub_ = nh_.subscribe("row_controller/parameter_updates", 1, &OperatorPanel::updatesCb, this);
  timer_->start(100);
}

void OperatorPanel::stateCb(const orchard_msgs::ControllerState::ConstPtr& msg)
{
  controller_.received = true;
  controller_.state = msg->state;
  controller_.mode = msg->mode;
  controller_.reason = msg->reason;
  controller_.detail = msg->detail;
  controller_.latched = msg->latched;
  controller_.armed = msg->armed;
  controller_.speed = msg->speed;
  controller_.speed_setpoint = msg->speed_setpoint;
  controller_.estimate_age = msg->estimate_age;
  state_arrival_ = std::chrono::steady_clock::now();
  refresh();  // a change shows at once, not at the next tick
}

void OperatorPanel::estimateCb(const orchard_msgs::RowEstimate::ConstPtr& msg)
{
  estimate_.received = true;
  estimate_.valid = msg->valid;
  estimate_.confidence = msg->confidence;
}

void OperatorPanel::feedbackCb(const orchard_msgs::DriveBlockActionFeedback::ConstPtr& msg)
{
  lane_.received = true;
  lane_.phase = msg->feedback.phase;
  lane_.lane = msg->feedback.lane;
}

void OperatorPanel::descriptionCb(const dynamic_reconfigure::ConfigDescription::ConstPtr& msg)
{
  for (const auto& p : msg->min.doubles)
  {
    if (p.name == "speed")
    {
      min_speed_ = p.value;
    }
  }
  for (const auto& p : msg->max.doubles)
  {
    if (p.name == "speed")
    {
      max_speed_ = p.value;
    }
  }
  if (!std::isnan(max_speed_))
  {
    speed_box_->setRange(min_speed_, max_speed_);
  }
}

void OperatorPanel::updatesCb(const dynamic_reconfigure::Config::ConstPtr& msg)
{
  for (const auto& p : msg->doubles)
  {
    // the box follows the controller's speed until the operator edits it
    if (p.name == "speed" && (!speed_known_ || !speed_box_->hasFocus()))
    {
      speed_box_->setValue(p.value);
      speed_known_ = true;
    }
  }
}

void OperatorPanel::trigger(const std::string& name)
{
  const std::string service = "row_controller/" + name;
  setStatus(name + ": calling " + service);
  std::shared_ptr<Mailbox> box = mailbox_;
  // a blocking call in rviz's thread would freeze the display while it waits
  std::thread(
      [box, name, service]()
      {
        std_srvs::Trigger srv;
        std::string line;
        if (!ros::service::exists(service, false))
        {
          line = callText(name, false, false, service + " not available");
        }
        else if (!ros::service::call(service, srv))
        {
          line = callText(name, false, false, "call of " + service + " failed");
        }
        else
        {
          line = callText(name, true, srv.response.success, srv.response.message);
        }
        std::lock_guard<std::mutex> lock(box->mutex);
        box->lines.push_back(line);
      })
      .detach();
}

void OperatorPanel::onArm() { trigger("arm"); }
void OperatorPanel::onPause() { trigger("pause"); }
void OperatorPanel::onResume() { trigger("resume"); }
void OperatorPanel::onStop() { trigger("stop"); }

void OperatorPanel::setSpeed(double speed_mps)
{
  speed_box_->setValue(speed_mps);
  onSetSpeed();
}

void OperatorPanel::onSetSpeed()
{
  const double speed = speed_box_->value();
  const std::string error = speedError(speed, min_speed_, max_speed_);
  if (!error.empty())
  {
    setStatus(callText("speed", false, false, error));
    return;
  }
  const std::string service = "row_controller/set_parameters";
  setStatus("speed: calling " + service);
  std::shared_ptr<Mailbox> box = mailbox_;
  std::thread(
      [box, service, speed]()
      {
        dynamic_reconfigure::Reconfigure srv;
        dynamic_reconfigure::DoubleParameter p;
        p.name = "speed";
        p.value = speed;
        srv.request.config.doubles.push_back(p);
        std::string line;
        if (!ros::service::exists(service, false))
        {
          line = callText("speed", false, false, service + " not available");
        }
        else if (!ros::service::call(service, srv))
        {
          line = callText("speed", false, false, "call of " + service + " failed");
        }
        else
        {
          // the server answers with the settings it applied (it may refuse or clamp)
          double applied = std::numeric_limits<double>::quiet_NaN();
          for (const auto& d : srv.response.config.doubles)
          {
            if (d.name == "speed")
            {
              applied = d.value;
            }
          }
          line = callText("speed", true, applied == speed, "set-point " + fixed(applied, 2) + " m/s");
        }
        std::lock_guard<std::mutex> lock(box->mutex);
        box->lines.push_back(line);
      })
      .detach();
}

std::string OperatorPanel::status() const { return status_line_; }

void OperatorPanel::setStatus(const std::string& line)
{
  status_line_ = line;
  setElided(status_, line);
}

void OperatorPanel::refresh()
{
  {
    std::lock_guard<std::mutex> lock(mailbox_->mutex);
    while (!mailbox_->lines.empty())
    {
      setStatus(mailbox_->lines.front());
      mailbox_->lines.pop_front();
    }
  }
  const double since = std::chrono::duration<double>(std::chrono::steady_clock::now() - state_arrival_).count();
  const bool alive = controllerAlive(controller_.received, since);
  setElided(state_, stateText(controller_, alive));
  setElided(reason_, reasonText(controller_));
  setElided(latched_, latchedText(controller_));
  setElided(lane_label_, laneText(lane_));
  setElided(speed_label_, speedText(controller_));
  setElided(estimate_label_, estimateText(controller_, estimate_));
  setElided(status_, status_line_);  // again: the width may have changed
  buttons_ = buttonsFor(controller_, alive);
  arm_button_->setEnabled(buttons_.arm);
  pause_button_->setEnabled(buttons_.pause);
  resume_button_->setEnabled(buttons_.resume);
  stop_button_->setEnabled(buttons_.stop);
  speed_button_->setEnabled(buttons_.speed);
}

}  // namespace orchard_rviz

PLUGINLIB_EXPORT_CLASS(orchard_rviz::OperatorPanel, rviz::Panel)
