stereoped_add_test(tracker tracker SOURCES tracker_test.cc DEPS stereoped_tracker)
