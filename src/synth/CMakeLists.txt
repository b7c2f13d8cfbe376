# synth: synthetic rectified stereo sequences of a street with exact ground truth (KITTI layout).
# Image files (photographs read for --textures, PNGs written) go through dataset/image_file.hpp
# (libpng/libjpeg); synth itself needs no OpenCV.
slamtune_add_layer(synth DEPENDS slamtune_core slamtune_traj slamtune_dataset Threads::Threads)
# No errno from sqrt/exp: lets the compiler inline them in the per-pixel loops (same results).
target_compile_options(slamtune_synth PRIVATE -fno-math-errno)
