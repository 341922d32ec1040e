#!/usr/bin/env python3
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""orchard_rviz's operator panel in real rviz under Xvfb against the simulator, waiting
for arming (sim.launch arm:=false).

rviz opens ~config (orchard_bringup's orchard.rviz); the screen is
screenshotted once a second until the panel shows its enabled Arm button
(the panel's teal, a compact blob of button size). The screenshot is kept at
~output. The test then clicks Arm with xdotool (a real X pointer event) and
expects the controller to report armed, cmd_vel and the simulator's
odometry to move forward, and the Arm button to grey out; then it types a
speed into the panel's box, clicks Set speed and expects the controller's
speed_setpoint to follow (dynamic_reconfigure); then it clicks the red Stop
button and expects the controller disarmed and cmd_vel at zero.

Parameters: ~config (rviz file), ~output (png path), ~timeout (s to wait for
the panel), ~colour_tolerance (0..255 per channel).
"""
import os
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from geometry_msgs.msg import Twist
from matplotlib import image as mpimg
from nav_msgs.msg import Odometry
from orchard_msgs.msg import ControllerState
from scipy import ndimage

PKG = "orchard_tests"
ARM_COLOUR = (0, 150, 136)    # the panel's style sheet, QPushButton#arm:enabled
STOP_COLOUR = (198, 40, 40)   # QPushButton#stop:enabled
MIN_BUTTON_PIXELS = 300       # a button of ~70 x 25 px, less its label
SPEED = 0.6                   # m/s, set through the panel (sim.launch's default 0.36)


def find_button(path, colour, tol):
    """The centre (x, y, px) of the largest blob of colour in a screenshot,
    and its size in pixels; None when no blob of button size and shape is there.
    """
    img = np.rint(mpimg.imread(path)[:, :, :3] * 255).astype(int)
    mask = np.abs(img - np.array(colour)).max(axis=2) <= tol
    labels, n = ndimage.label(mask)
    if n == 0:
        return None
    sizes = ndimage.sum(mask, labels, range(1, n + 1))
    k = int(np.argmax(sizes)) + 1
    ys, xs = np.nonzero(labels == k)
    w, h = xs.max() - xs.min() + 1, ys.max() - ys.min() + 1
    # a push button: wider than tall, not a large area of the 3D view
    if sizes[k - 1] < MIN_BUTTON_PIXELS or not (w > h and w < 400 and h < 80):
        return None
    return int((xs.min() + xs.max()) // 2), int((ys.min() + ys.max()) // 2), int(sizes[k - 1])


def speed_row(path, stop_xy, max_down=80):
    """The y (px) of the speed row below the Stop button: the middle between
    the top and bottom border of the Set speed button, found by walking down
    from Stop's centre column to the first two dark (border) pixel rows after
    a light gap; None when they are not found.
    """
    img = np.rint(mpimg.imread(path)[:, :, :3] * 255).astype(int)
    x, y = stop_xy
    column = img[y:y + max_down, x - 2:x + 3].mean(axis=(1, 2))
    light = np.nonzero(column > 200)[0]      # the first light row below Stop's face
    if light.size == 0:
        return None
    dark = [i for i in range(light[0], len(column)) if column[i] < 200]
    if not dark:
        return None
    top = dark[0]
    # the bottom border: the last dark row of the next run after light rows
    rest = [i for i in dark if i > top + 10]
    if not rest:
        return None
    return y + (top + rest[0]) // 2


class OperatorPanelRviz(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node("operator_panel_rviz")
        cls.config = rospy.get_param("~config")
        cls.output = rospy.get_param("~output", os.path.join(
            os.environ.get("ROS_HOME", tempfile.gettempdir()), "rviz_operator_panel.png"))
        cls.timeout = float(rospy.get_param("~timeout", 45.0))
        cls.tol = int(rospy.get_param("~colour_tolerance", 30))
        cls.lock = threading.Lock()
        cls.state = None
        cls.states = []         # (wall s, armed) of every state received
        cls.cmd = None
        cls.odom_speed = None
        rospy.Subscriber("row_controller/state", ControllerState, cls.on_state, queue_size=20)
        rospy.Subscriber("cmd_vel", Twist, cls.on_cmd, queue_size=5)
        rospy.Subscriber("odom", Odometry, cls.on_odom, queue_size=5)
        cls.shots = tempfile.mkdtemp(prefix="rviz_panel_")
        cls.xvfb = subprocess.Popen(["Xvfb", "-displayfd", "1", "-screen", "0", "1280x800x24",
                                     "-nolisten", "tcp"], stdout=subprocess.PIPE,
                                    stderr=subprocess.DEVNULL)
        display = cls.xvfb.stdout.readline().decode().strip()
        cls.env = dict(os.environ, DISPLAY=":" + display, LIBGL_ALWAYS_SOFTWARE="1")
        cls.rviz = None

    @classmethod
    def tearDownClass(cls):
        for proc in (cls.rviz, cls.xvfb):
            if proc is not None and proc.poll() is None:
                proc.terminate()
                try:
                    proc.wait(20)
                except subprocess.TimeoutExpired:
                    proc.kill()

    @classmethod
    def on_state(cls, msg):
        with cls.lock:
            cls.state = msg
            cls.states.append((time.monotonic(), msg.armed))

    @classmethod
    def on_cmd(cls, msg):
        with cls.lock:
            cls.cmd = msg.linear.x

    @classmethod
    def on_odom(cls, msg):
        with cls.lock:
            cls.odom_speed = msg.twist.twist.linear.x

    def shot(self, name):
        """A screenshot of the whole screen; its path."""
        path = os.path.join(self.shots, name)
        # PNG24: RGB even when the screen is still all grey (no grey-scale file)
        subprocess.run(["import", "-window", "root", "PNG24:" + path], env=self.env,
                       check=True, timeout=20)
        return path

    def wait_for_button(self, colour, deadline):
        """Screenshots once a second until the button of colour shows.

        :returns: (x, y, pixels, screenshot path), or (None, last path).
        """
        i, path = 0, None
        while time.monotonic() < deadline:
            self.assertIsNone(self.rviz.poll(), "rviz exited (%s)" % self.rviz.poll())
            i += 1
            path = self.shot("shot_%03d.png" % i)
            found = find_button(path, colour, self.tol)
            if found:
                return found + (path,)
            time.sleep(1.0)
        return None, path

    def click(self, x, y):
        subprocess.run(["xdotool", "mousemove", str(x), str(y), "click", "1"], env=self.env,
                       check=True, timeout=10)

    def wait_until(self, cond, timeout):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with self.lock:
                if cond():
                    return True
            time.sleep(0.05)
        return False

    def test_arm_and_stop_from_the_panel(self):
        self.assertTrue(self.wait_until(lambda: self.state is not None, 30.0),
                        "no row_controller/state within 30 s")
        self.assertFalse(self.state.armed, "controller armed before the panel was used")
        if os.path.exists(self.output):
            os.remove(self.output)
        self.rviz = subprocess.Popen(["rviz", "-d", self.config], env=self.env,
                                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        found = self.wait_for_button(ARM_COLOUR, time.monotonic() + self.timeout)
        self.assertIsNotNone(found[0], "no enabled Arm button (colour %s) on the screen within "
                             "%.0f s; last screenshot %s" % (ARM_COLOUR, self.timeout, found[-1]))
        x, y, px, path = found
        os.replace(path, self.output)
        print("Arm button at (%d, %d), %d px; screenshot %s" % (x, y, px, self.output))
        with self.lock:
            self.assertFalse(self.state.armed, "controller armed before the click")
            self.assertEqual(self.cmd or 0.0, 0.0, "cmd_vel moving before the click")
        clicked = time.monotonic()
        self.click(x, y)

        self.assertTrue(self.wait_until(lambda: self.state.armed, 5.0),
                        "controller not armed within 5 s of the click")
        with self.lock:
            armed_at = next(t for t, armed in self.states if armed)
        print("armed %.2f s after the click" % (armed_at - clicked))
        self.assertTrue(self.wait_until(lambda: (self.cmd or 0.0) > 0.0, 15.0),
                        "cmd_vel not > 0 within 15 s of arming (state %s, reason %s)"
                        % (self.state.state, self.state.reason))
        self.assertTrue(self.wait_until(lambda: (self.odom_speed or 0.0) > 0.05, 15.0),
                        "the simulated tractor does not move (odom %s m/s)" % self.odom_speed)
        print("moving: cmd_vel %.2f m/s, odom %.2f m/s" % (self.cmd, self.odom_speed))

        # armed: the Arm button greys out
        stop = self.wait_for_button(STOP_COLOUR, time.monotonic() + 10.0)
        self.assertIsNotNone(stop[0], "no Stop button (colour %s) on the screen" % (STOP_COLOUR,))
        self.assertIsNone(find_button(stop[-1], ARM_COLOUR, self.tol),
                          "Arm still enabled while armed (%s)" % stop[-1])

        # the speed: the box below Arm, Set speed below Stop (dynamic_reconfigure)
        sy = speed_row(stop[-1], stop[:2])
        self.assertIsNotNone(sy, "no speed row below Stop in %s" % stop[-1])
        self.assertNotAlmostEqual(self.state.speed_setpoint, SPEED, places=3)
        self.click(x, sy)
        subprocess.run(["xdotool", "key", "ctrl+a", "type", "%.2f" % SPEED], env=self.env,
                       check=True, timeout=10)
        self.click(stop[0], sy)
        self.assertTrue(self.wait_until(
            lambda: abs(self.state.speed_setpoint - SPEED) < 1e-6, 5.0),
            "speed_setpoint %.3f m/s, not %.2f, 5 s after Set speed"
            % (self.state.speed_setpoint, SPEED))

        # Stop disarms
        self.click(stop[0], stop[1])
        self.assertTrue(self.wait_until(lambda: not self.state.armed, 5.0),
                        "controller still armed 5 s after Stop")
        self.assertTrue(self.wait_until(lambda: self.cmd == 0.0, 2.0),
                        "cmd_vel not zero after Stop (%s m/s)" % self.cmd)


if __name__ == "__main__":
    rostest.rosrun(PKG, "operator_panel_rviz", OperatorPanelRviz, sys.argv)
