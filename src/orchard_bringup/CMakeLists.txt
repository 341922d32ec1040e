cmake_minimum_required(VERSION 3.0.2)
project(orchard_bringup)

find_package(catkin REQUIRED)
catkin_package()
