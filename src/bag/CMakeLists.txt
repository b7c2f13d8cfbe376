# bag: ROS 1 bags in (`slamtune dataset from-bag`), read with Debian's librosbag-storage-dev and
# the sensor_msgs / geometry_msgs / nav_msgs headers (scripts/install-deps.sh installs them).
# Without them the layer is left out and the verb says how to get it. The libraries are found
# one by one: Debian's rosbag_storage.pc requires a pluginlib.pc that Debian does not ship.
set(slamtune_ros_libraries rosbag_storage roslz4 rostime cpp_common roscpp_serialization
                           console_bridge boost_filesystem)
set(slamtune_ros_found TRUE)
set(slamtune_ros_paths)
foreach(library IN LISTS slamtune_ros_libraries)
  find_library(SLAMTUNE_ROS_${library} ${library})
  if(NOT SLAMTUNE_ROS_${library})
    set(slamtune_ros_found FALSE)
  endif()
  list(APPEND slamtune_ros_paths ${SLAMTUNE_ROS_${library}})
endforeach()
find_path(SLAMTUNE_ROS_MSGS sensor_msgs/Image.h)
find_path(SLAMTUNE_ROS_BAG rosbag/bag.h)
# Debian nests the headers of rosbag's plugin machinery one folder deeper
# (/usr/include/pluginlib/pluginlib/...); bag.h includes them.
set(slamtune_ros_nested)
foreach(package pluginlib class_loader rcpputils rcutils ament_index_cpp)
  if(EXISTS /usr/include/${package}/${package})
    list(APPEND slamtune_ros_nested /usr/include/${package})
  endif()
endforeach()
if(NOT slamtune_ros_found OR NOT SLAMTUNE_ROS_MSGS OR NOT SLAMTUNE_ROS_BAG
   OR NOT EXISTS /usr/include/pluginlib/pluginlib/class_loader.hpp
   OR NOT EXISTS ${SLAMTUNE_ROS_MSGS}/nav_msgs/Odometry.h
   OR NOT EXISTS ${SLAMTUNE_ROS_MSGS}/geometry_msgs/TransformStamped.h)
  message(STATUS "ROS bag support off: install librosbag-storage-dev libsensor-msgs-dev "
                 "libgeometry-msgs-dev libnav-msgs-dev (scripts/install-deps.sh)")
  return()
endif()
slamtune_add_layer(bag DEPENDS slamtune_dataset slamtune_core yaml-cpp fmt::fmt)
target_include_directories(slamtune_bag SYSTEM PUBLIC ${slamtune_ros_nested})
target_link_libraries(slamtune_bag PUBLIC ${slamtune_ros_paths})
target_compile_definitions(slamtune_bag PUBLIC SLAMTUNE_HAVE_ROSBAG=1)
# The one file with ROS headers is C++17: Debian's generated message headers use
# std::allocator<void>::rebind, removed in C++20 (the last -std option wins).
set_source_files_properties(ros_bag_io.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
