#!/usr/bin/env python3
# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Opens config/orchard.rviz in real rviz under Xvfb (software GL) against the
running simulation, saves a screenshot and checks that the row-line markers
(namespace `rows` of row_markers) are drawn in it: the screenshot's 3D view
must hold at least ~min_pixels pixels of the marker colour, read from the
markers themselves.

rviz is screenshotted every 2 s until the markers show, at most ~settle_s +
60 s. Parameters: ~config (rviz file), ~output (png path), ~settle_s (s),
~min_pixels, ~colour_tolerance (0..255 per channel).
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
from matplotlib import image as mpimg
from visualization_msgs.msg import Marker, MarkerArray

PKG = "orchard_bringup"


class RvizScreenshot(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node("rviz_screenshot")
        cls.config = rospy.get_param("~config")
        cls.output = rospy.get_param("~output", os.path.join(
            os.environ.get("ROS_HOME", tempfile.gettempdir()), "rviz_screenshot.png"))
        cls.settle_s = float(rospy.get_param("~settle_s", 15.0))
        cls.min_pixels = int(rospy.get_param("~min_pixels", 400))
        cls.tol = int(rospy.get_param("~colour_tolerance", 40))
        cls.colour = None
        cls.seen = threading.Event()
        rospy.Subscriber("row_markers", MarkerArray, cls.on_markers, queue_size=5)

    @classmethod
    def on_markers(cls, msg):
        for m in msg.markers:
            if m.ns == "rows" and m.action == Marker.ADD and m.points:
                c = m.colors[0] if m.colors else m.color
                cls.colour = tuple(int(round(255 * v)) for v in (c.r, c.g, c.b))
                cls.seen.set()
                return

    def count(self, path, colour):
        """Pixels of the marker colour in the 3D view of a screenshot."""
        img = np.rint(mpimg.imread(path)[:, :, :3] * 255).astype(int)
        # the 3D view: right of the left dock, between toolbar and time panel
        view = img[70:700, 360:1270]
        return int((np.abs(view - colour).max(axis=2) <= self.tol).sum())

    def capture_until(self, colour):
        """Runs rviz under Xvfb and screenshots it every 2 s until the markers
        show (or ~settle_s + 60 s pass).

        :returns: (pixels of the marker colour, screenshot path).
        """
        shots = tempfile.mkdtemp(prefix="rviz_shots_")
        stop = os.path.join(shots, "stop")
        script = ("rviz -d '%s' > /dev/null 2>&1 & pid=$!; i=0; "
                  "while [ ! -e '%s' ] && [ $i -lt %d ]; do sleep 2; i=$((i+1)); "
                  "import -window root '%s/tmp.png' && mv '%s/tmp.png' '%s/shot_$i.png'; done; "
                  "kill $pid; wait $pid" % (self.config, stop, int(self.settle_s + 60) // 2,
                                            shots, shots, shots))
        env = dict(os.environ, LIBGL_ALWAYS_SOFTWARE="1")
        proc = subprocess.Popen(["xvfb-run", "-a", "-s", "-screen 0 1280x800x24", "bash", "-c",
                                 script], env=env)
        best, best_path, seen = 0, None, set()
        try:
            while proc.poll() is None:
                for name in sorted(os.listdir(shots)):
                    if not name.startswith("shot_") or name in seen:
                        continue
                    seen.add(name)
                    path = os.path.join(shots, name)
                    n = self.count(path, colour)
                    if n >= best:
                        best, best_path = n, path
                if best >= self.min_pixels:
                    break
                time.sleep(0.5)   # poll for the next screenshot
        finally:
            open(stop, "w").close()
            proc.wait(60)
        if best_path:
            os.replace(best_path, self.output)
        return best, len(seen)

    def test_row_markers_in_screenshot(self):
        self.assertTrue(self.seen.wait(60.0), "no row markers (ns 'rows') within 60 s")
        colour = np.array(self.colour)
        # the marker colour must not be one the rest of the scene uses
        for other in ((255, 255, 0), (255, 120, 0), (40, 40, 40), (130, 130, 130)):
            self.assertGreater(np.abs(colour - other).max(), self.tol,
                               "row marker colour %s too close to %s" % (self.colour, other))
        if os.path.exists(self.output):
            os.remove(self.output)
        count, shots = self.capture_until(colour)
        self.assertTrue(os.path.exists(self.output), "no screenshot written")
        print("row marker colour %s: %d pixels in the 3D view (need %d) after %d screenshots; "
              "screenshot %s" % (self.colour, count, self.min_pixels, shots, self.output))
        self.assertGreaterEqual(count, self.min_pixels)


if __name__ == "__main__":
    rostest.rosrun(PKG, "rviz_screenshot", RvizScreenshot, sys.argv)
