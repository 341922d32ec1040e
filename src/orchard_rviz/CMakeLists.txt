# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.10)
project(orchard_rviz)

find_package(catkin REQUIRED COMPONENTS dynamic_reconfigure orchard_msgs pluginlib roscpp rviz std_srvs)
find_package(Qt5 REQUIRED COMPONENTS Widgets)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_model
  CATKIN_DEPENDS dynamic_reconfigure orchard_msgs pluginlib roscpp rviz std_srvs
)

include_directories(include)

# ---- the panel's logic: no Qt, no ROS ----
add_library(${PROJECT_NAME}_model src/panel_model.cpp)
target_compile_features(${PROJECT_NAME}_model PUBLIC cxx_std_17)
target_compile_options(${PROJECT_NAME}_model PRIVATE -Wall -Wextra)

# ---- the rviz panel (pluginlib plugin orchard_rviz/OperatorPanel) ----
set(CMAKE_AUTOMOC ON)
add_library(${PROJECT_NAME}_panel include/${PROJECT_NAME}/operator_panel.h src/operator_panel.cpp)
target_include_directories(${PROJECT_NAME}_panel SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_compile_options(${PROJECT_NAME}_panel PRIVATE -Wall -Wextra)
target_link_libraries(${PROJECT_NAME}_panel ${PROJECT_NAME}_model Qt5::Widgets ${catkin_LIBRARIES})
add_dependencies(${PROJECT_NAME}_panel ${catkin_EXPORTED_TARGETS})
set(CMAKE_AUTOMOC OFF)

install(TARGETS ${PROJECT_NAME}_model ${PROJECT_NAME}_panel
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES plugin_description.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_panel_model test/test_panel_model.cpp)
  target_link_libraries(test_panel_model ${PROJECT_NAME}_model)
endif()
