# stereoped_add_library(NAME SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
# One library per folder. Headers are included as "folder/file.h", and each library sees only
# its own folder and those of the libraries it links: its include root is a folder of the build
# tree holding one link, <folder> -> the source folder, so a stage that includes "app/..." (or any
# library it does not link) does not compile. None is installed: the public interface
# (stereoped/, libstereoped.so) holds them all, privately.
function(stereoped_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  add_library(stereoped::${name} ALIAS ${name})
  get_filename_component(folder ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  set(root ${PROJECT_BINARY_DIR}/include_roots/${name})
  if(NOT EXISTS ${root}/${folder})
    file(MAKE_DIRECTORY ${root})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${root}/${folder} SYMBOLIC)
  endif()
  target_include_directories(${name} PUBLIC ${root})
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS} stereoped_build_flags)
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  if(STEREOPED_FAST_BUILD)
    # A few unity units per library: each unit parses OpenCV, Eigen and JSON once for up to
    # eight sources (the build is mostly that parsing and its template instantiations).
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
endfunction()

# stereoped_add_test(MODULE NAME SOURCES ... DEPS ... [OWN_BINARY])
# ctest name is MODULE/NAME so that `ctest -R ^stereo/` runs one module alone. Tests may include
# from anywhere in the tree (their fixtures live under tests/).
# The test files of a module are linked into one executable, test_MODULE: one link instead of
# one per file, and with STEREOPED_FAST_BUILD unity units of up to 8 test files, which share
# their GoogleTest, OpenCV and JSON instantiations. Each file's ctest entry runs the suites that
# file defines (--gtest_filter), so a suite name belongs to one file of its module; configuring
# fails when it does not, or when a file defines no suite that can be found. OWN_BINARY gives the
# file an executable of its own, test_MODULE_NAME, that runs whole (sources compiled with
# definitions of their own). The entry's command is kept in the global property
# STEREOPED_TEST_COMMAND_MODULE_NAME.
function(stereoped_add_test module name)
  cmake_parse_arguments(ARG "OWN_BINARY" "" "SOURCES;DEPS" ${ARGN})
  if(ARG_OWN_BINARY)
    set(target test_${module}_${name})
    add_executable(${target} ${ARG_SOURCES})
    set(command ${target})
  else()
    set(target test_${module})
    if(NOT TARGET ${target})
      add_executable(${target})
      if(STEREOPED_FAST_BUILD)
        set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
      endif()
    endif()
    target_sources(${target} PRIVATE ${ARG_SOURCES})
    set(patterns)
    foreach(source ${ARG_SOURCES})
      get_filename_component(path ${source} ABSOLUTE)
      # TEST(Suite, ...), TEST_F(Suite, ...), TEST_P(Suite, ...) at the start of a line, as
      # clang-format leaves them. Only the macro and the suite are matched: a whole line could
      # hold brackets or semicolons, which CMake's lists do not keep apart.
      file(READ ${path} text)
      string(REGEX MATCHALL "\nTEST(_F|_P)?\\(" starts "\n${text}")
      string(REGEX MATCHALL "\nTEST(_F|_P)?\\([A-Za-z0-9_]+," heads "\n${text}")
      list(LENGTH starts n_starts)
      list(LENGTH heads n_heads)
      if(NOT n_starts EQUAL n_heads)
        message(FATAL_ERROR "${path}: a TEST, TEST_F or TEST_P whose suite name is not on its "
                            "first line (${n_heads} of ${n_starts} read)")
      endif()
      foreach(head ${heads})
        string(REGEX REPLACE "^\nTEST(_F|_P)?\\(([A-Za-z0-9_]+),$" "\\2" suite "${head}")
        get_property(owner GLOBAL PROPERTY STEREOPED_SUITE_${module}_${suite})
        if(owner AND NOT owner STREQUAL path)
          message(FATAL_ERROR "test suite ${suite} is defined in ${owner} and in ${path}: a "
                              "suite belongs to one file of tests/${module}/")
        endif()
        set_property(GLOBAL PROPERTY STEREOPED_SUITE_${module}_${suite} ${path})
        # Value-parameterised suites run as <instantiation>/<suite>.<test>/<n>.
        list(APPEND patterns "${suite}.*" "*/${suite}.*")
      endforeach()
    endforeach()
    list(REMOVE_DUPLICATES patterns)
    if(NOT patterns)
      message(FATAL_ERROR "${module}/${name}: no TEST, TEST_F or TEST_P found in ${ARG_SOURCES}")
    endif()
    list(JOIN patterns ":" filter)
    set(command ${target} --gtest_filter=${filter})
  endif()
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} stereoped_test_support GTest::gtest_main
                                          stereoped_build_flags)
  add_test(NAME ${module}/${name} COMMAND ${command})
  # For a second entry that runs the same tests in another environment.
  set_property(GLOBAL PROPERTY STEREOPED_TEST_COMMAND_${module}_${name} "${command}")
  set_tests_properties(${module}/${name} PROPERTIES
      ENVIRONMENT "STEREOPED_DATA_DIR_DEFAULT=${STEREOPED_DATA_DIR};STEREOPED_SHARE_DIR=${PROJECT_SOURCE_DIR}/data"
      LABELS ${module}
      # A GoogleTest skip (data missing outside CI, an instruction this CPU lacks) is reported
      # by ctest as skipped, not as passed.
      SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endfunction()
