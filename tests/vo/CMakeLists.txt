# The end-to-end tests render their sequence with the synth layer when it is present.
set(vo_test_deps slamtune_vo slamtune_traj)
if(TARGET slamtune_synth)
  list(APPEND vo_test_deps slamtune_synth)
endif()
slamtune_add_test_folder(vo DEPENDS ${vo_test_deps})
if(TARGET slamtune_synth)
  target_compile_definitions(test_vo PRIVATE SLAMTUNE_HAVE_SYNTH=1)
endif()
# The exit-code test runs the stvo program itself; the lens-accuracy test also `slamtune ape`.
add_dependencies(test_vo stvo slamtune)
