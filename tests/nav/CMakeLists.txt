# tests/nav: codec, drive/odometry/loop unit tests; kobuki-robot against a simulated Kobuki on a pty.
ks_add_gtest(nav_codec_test SOURCES codec_test.cpp LIBS ks_nav)
ks_add_gtest(nav_motion_test SOURCES motion_test.cpp LIBS ks_nav)
