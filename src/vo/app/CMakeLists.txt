# stvo's command line reports its errors as slamtune's programs do (cli/option_errors).
add_executable(stvo main.cpp ${SLAMTUNE_SOURCE_ROOT}/cli/option_errors.cpp)
target_link_libraries(stvo PRIVATE slamtune_vo CLI11::CLI11)
slamtune_set_warnings(stvo)
