# The bag layer exists only with Debian's ROS 1 packages (src/bag/CMakeLists.txt).
if(TARGET slamtune_bag)
  slamtune_add_test_folder(bag DEPENDS slamtune_bag slamtune_synth slamtune_traj)
endif()
