# synth: synthetic rectified stereo sequences of a street with exact ground truth (KITTI layout).
# OpenCV is used only to read photographs (--textures) and to write PNG files; its imported
# targets carry their include directories as SYSTEM, so its headers raise no warnings here.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
slamtune_add_layer(synth DEPENDS slamtune_core slamtune_traj opencv_core opencv_imgproc opencv_imgcodecs
                   Threads::Threads)
# No errno from sqrt/exp: lets the compiler inline them in the per-pixel loops (same results).
target_compile_options(slamtune_synth PRIVATE -fno-math-errno)
