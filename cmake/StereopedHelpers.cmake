# stereoped_add_library(NAME [NO_INSTALL] SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
# One library per folder. Headers are included as "folder/file.h", and each library sees only
# its own folder and those of the libraries it links: its include root is a folder of the build
# tree holding one link, <folder> -> the source folder, so a stage that includes "app/..." (or any
# library it does not link) does not compile. Installed, the headers are under
# include/stereoped/<folder>/.
function(stereoped_add_library name)
  cmake_parse_arguments(ARG "NO_INSTALL" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  add_library(stereoped::${name} ALIAS ${name})
  get_filename_component(folder ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  set(root ${PROJECT_BINARY_DIR}/include_roots/${name})
  if(NOT EXISTS ${root}/${folder})
    file(MAKE_DIRECTORY ${root})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${root}/${folder} SYMBOLIC)
  endif()
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${root}>
                                            $<INSTALL_INTERFACE:include/stereoped>)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS} stereoped_build_flags)
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  if(STEREOPED_FAST_BUILD)
    # A few unity units per library: each unit parses OpenCV, Eigen and JSON once for up to
    # eight sources (the build is mostly that parsing and its template instantiations).
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
  if(ARG_NO_INSTALL)
    return()
  endif()
  install(TARGETS ${name} EXPORT stereopedTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/stereoped/${folder}
          FILES_MATCHING PATTERN "*.h")
endfunction()

# stereoped_add_test(MODULE NAME SOURCES ... DEPS ...)
# ctest name is MODULE/NAME so that `ctest -R ^stereo/` runs one module alone. Tests may include
# from anywhere in the tree (their fixtures live under tests/).
function(stereoped_add_test module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  set(target test_${module}_${name})
  add_executable(${target} ${ARG_SOURCES})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} stereoped_test_support GTest::gtest_main stereoped_build_flags)
  add_test(NAME ${module}/${name} COMMAND ${target})
  set_tests_properties(${module}/${name} PROPERTIES
      ENVIRONMENT "STEREOPED_DATA_DIR_DEFAULT=${STEREOPED_DATA_DIR};STEREOPED_SHARE_DIR=${PROJECT_SOURCE_DIR}/data"
      LABELS ${module})
endfunction()
