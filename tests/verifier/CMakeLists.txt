# Tests of the verifier stage.
stereoped_add_test(verifier network SOURCES network_test.cc DEPS stereoped_verifier)
stereoped_add_test(verifier weights SOURCES weights_test.cc DEPS stereoped_verifier)
stereoped_add_test(verifier verifier SOURCES verifier_test.cc DEPS stereoped_verifier opencv_imgcodecs opencv_imgproc)
stereoped_add_test(verifier trainer SOURCES trainer_test.cc DEPS stereoped_verifier)
stereoped_add_test(verifier decision_rule SOURCES decision_rule_test.cc DEPS stereoped_verifier)
