# What every library shares and nothing else needs: the options-check helper, the loader of the
# OpenCV modules that are loaded only when used (opencv_extras.h says why), and the grid filters
# the labeller and the ROI extractor run without allocating (grid_filters.h, grid_components.h),
# the STEREOPED_CPU switch of the hot loops' instruction-set paths (cpu_paths.h), and the
# allocator setting the programs start with (memory_reuse.h), and the file and YAML-field readers
# of every file format (text_file.h, yaml_text.h), and the stereo pair and the interface of
# the sources that give them (stereo_frame.h).
stereoped_add_library(stereoped_common
  SOURCES
    options_check.cc
    opencv_extras.cc
    grid_filters.cc
    grid_components.cc
    cpu_paths.cc
    memory_reuse.cc
    text_file.cc
    yaml_text.cc
    stereo_frame.cc
  PUBLIC_DEPS opencv_core yaml-cpp
  PRIVATE_DEPS opencv_imgproc ${CMAKE_DL_LIBS})

# The module itself: OpenCV's videoio and ximgproc behind common/opencv_extras_api.h. In the
# build tree it sits where an installed one does relative to the program (bin/../lib/stereoped).
set(STEREOPED_MODULE_SUBDIR ${CMAKE_INSTALL_LIBDIR}/stereoped)
add_library(stereoped_opencv_extras MODULE opencv_extras_module.cc)
target_include_directories(stereoped_opencv_extras PRIVATE ${PROJECT_BINARY_DIR}/include_roots/stereoped_common)
target_link_libraries(stereoped_opencv_extras PRIVATE opencv_core opencv_videoio opencv_ximgproc
    stereoped_build_flags)
set_target_properties(stereoped_opencv_extras PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${STEREOPED_MODULE_SUBDIR})
install(TARGETS stereoped_opencv_extras LIBRARY DESTINATION ${STEREOPED_MODULE_SUBDIR})
target_compile_definitions(stereoped_common PRIVATE
    STEREOPED_MODULE_SUBDIR="${STEREOPED_MODULE_SUBDIR}"
    STEREOPED_BUILD_ROOT="${PROJECT_BINARY_DIR}"
    STEREOPED_BUILD_MODULE_DIR="${PROJECT_BINARY_DIR}/${STEREOPED_MODULE_SUBDIR}"
    STEREOPED_INSTALL_MODULE_DIR="${CMAKE_INSTALL_FULL_LIBDIR}/stereoped")
# Whatever links the loader can load the module: build it with them.
add_dependencies(stereoped_common stereoped_opencv_extras)
