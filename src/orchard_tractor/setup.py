# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
# Installs the orchard_tractor Python package (catkin_python_setup).
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(
    packages=["orchard_tractor"],
    package_dir={"": "src"},
))
