# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.0.2)
project(orchard_tractor)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()
