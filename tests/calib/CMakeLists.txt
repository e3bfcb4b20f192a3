stereoped_add_test(calib rig_io SOURCES rig_io_test.cc DEPS stereoped_calib opencv_calib3d)
