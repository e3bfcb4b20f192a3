# Tests of the verifier stage.
stereoped_add_test(verifier network SOURCES network_test.cc DEPS stereoped_verifier)
stereoped_add_test(verifier verifier SOURCES verifier_test.cc DEPS stereoped_verifier stereoped_io opencv_imgcodecs opencv_imgproc)
