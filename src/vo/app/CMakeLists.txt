add_executable(stvo main.cpp)
target_link_libraries(stvo PRIVATE slamtune_vo CLI11::CLI11)
slamtune_set_warnings(stvo)
