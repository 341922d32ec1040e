/*
 * Copyright (c) 2026, orchard_nav maintainers
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef ORCHARD_PERCEPTION_LINE_GEOMETRY_H
#define ORCHARD_PERCEPTION_LINE_GEOMETRY_H

namespace orchard_perception
{
/**
 * @brief A rigid 2D transform: the pose of a child frame (e.g. laser) in a
 * parent frame (e.g. base_link). A point p_child maps to
 * p_parent = R(yaw) * p_child + (x, y).
 */
struct Pose2D
{
  double x = 0.0;    ///< m
  double y = 0.0;    ///< m
  double yaw = 0.0;  ///< rad, counter-clockwise
};

/**
 * @brief A straight line in a plane frame, in "row form".
 *
 * angle is the direction of the line relative to the frame's x axis, in
 * (-pi/2, pi/2]; n = (-sin(angle), cos(angle)) is its left normal and the
 * line is the set of points p with n . p = offset. offset > 0: the line
 * passes to the left (+y side) of the origin, at perpendicular distance
 * |offset|.
 */
struct Line
{
  double angle = 0.0;   ///< rad, direction, in (-pi/2, pi/2]
  double offset = 0.0;  ///< m, signed perpendicular distance, + left
  int votes = 0;        ///< Hough accumulator votes of the peak (0 if not from a Hough)
  int inliers = 0;      ///< scan points used by the least-squares refinement (0 if none)
  double rms = 0.0;     ///< m, RMS perpendicular residual of the inliers (0 if none)
};

/**
 * @brief Normal (Hesse) form of the paper's eq. (2): x cos(theta) + y sin(theta) = r.
 */
struct NormalLine
{
  double r = 0.0;      ///< m, may be negative
  double theta = 0.0;  ///< rad, direction of the normal from the x axis
};

/// @brief Wraps an angle to (-pi, pi]. @param a rad. @return rad.
double wrapAngle(double a);

/// @brief Wraps a line direction to (-pi/2, pi/2] (a line has no sense). @param a rad. @return rad.
double wrapLineAngle(double a);

/**
 * @brief Converts the normal form x cos(theta) + y sin(theta) = r to row form.
 * @param n line in normal form (m, rad).
 * @return the same line with angle in (-pi/2, pi/2] and signed offset (m).
 */
Line fromNormalForm(const NormalLine& n);

/**
 * @brief Converts a row-form line to the normal form with r >= 0 and theta in (-pi, pi].
 * @param l line (rad, m).
 * @return normal form (m, rad).
 */
NormalLine toNormalForm(const Line& l);

/**
 * @brief Slope-intercept form y = m x + c of a normal-form line.
 * @param n line in normal form (m, rad); must not be parallel to the y axis.
 * @param[out] slope m (dimensionless).
 * @param[out] intercept c (m), the y of the line at x = 0.
 * @return false when the line is (nearly) parallel to the y axis (|sin(theta)| < 1e-9).
 */
bool toSlopeIntercept(const NormalLine& n, double* slope, double* intercept);

/**
 * @brief Expresses a line given in a child frame in its parent frame.
 * @param l line in the child frame (rad, m).
 * @param child_in_parent pose of the child frame in the parent frame.
 * @return the same line in the parent frame.
 */
Line transformLine(const Line& l, const Pose2D& child_in_parent);

/**
 * @brief Signed perpendicular distance of a point from a line (+ left of the line's direction).
 * @param l line (rad, m). @param x, y point (m). @return m.
 */
double signedDistance(const Line& l, double x, double y);

/**
 * @brief Along-line coordinate of a point: its projection on the line's direction,
 * measured from the foot of the perpendicular from the origin. @return m.
 */
double alongLine(const Line& l, double x, double y);

}  // namespace orchard_perception

#endif  // ORCHARD_PERCEPTION_LINE_GEOMETRY_H
