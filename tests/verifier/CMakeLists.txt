# Tests of the verifier stage.
stereoped_add_test(verifier network SOURCES network_test.cc DEPS stereoped_verifier)
