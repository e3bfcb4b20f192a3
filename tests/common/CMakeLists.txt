stereoped_add_test(common helpers SOURCES common_test.cc DEPS stereoped_common)
