stereoped_add_test(groundplane ground_plane SOURCES ground_plane_test.cc DEPS stereoped_groundplane)
stereoped_add_test(groundplane plane_refinement_residuals SOURCES plane_refinement_residuals_test.cc
    DEPS stereoped_groundplane)
stereoped_add_test(groundplane estimator SOURCES estimator_test.cc DEPS stereoped_groundplane)
stereoped_add_test(groundplane structure_labeler SOURCES structure_labeler_test.cc DEPS stereoped_groundplane)
stereoped_add_test(groundplane bahnhof_ground SOURCES bahnhof_ground_test.cc
    DEPS stereoped_groundplane stereoped_stereo stereoped_io)
stereoped_add_test(groundplane plane_refinement SOURCES plane_refinement_test.cc
    DEPS stereoped_groundplane Ceres::ceres)
