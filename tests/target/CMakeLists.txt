# Stand-in target programs (crash, hang, garbage, memory, stvo and stereo_kitti contracts), built
# beside the tests in <build>/bin and found there through SLAMTUNE_BINARY_DIR.
set(slamtune_fake_programs fake_slam fake_stvo fake_stereo_kitti)
foreach(program IN LISTS slamtune_fake_programs)
  add_executable(${program} ${CMAKE_CURRENT_SOURCE_DIR}/programs/${program}.cpp)
  slamtune_set_warnings(${program})
  # A stand-in must crash, leak and run out of memory as a real SLAM program does: under a
  # sanitizer its SIGSEGV would become the sanitizer's report and exit 1.
  if(SLAMTUNE_SANITIZE)
    target_compile_options(${program} PRIVATE -fno-sanitize=all)
    target_link_options(${program} PRIVATE -fno-sanitize=all)
  endif()
endforeach()
slamtune_add_test_folder(target DEPENDS slamtune_target slamtune_traj slamtune_core)
add_dependencies(test_target ${slamtune_fake_programs})
