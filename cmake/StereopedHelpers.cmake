# stereoped_add_library(NAME SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
# One library per stage folder; headers are included as "folder/file.h" from the project root.
function(stereoped_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  add_library(stereoped::${name} ALIAS ${name})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS} stereoped_build_flags)
endfunction()

# stereoped_add_test(MODULE NAME SOURCES ... DEPS ...)
# ctest name is MODULE/NAME so that `ctest -R ^stereo/` runs one module alone.
function(stereoped_add_test module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  set(target test_${module}_${name})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} stereoped_test_support GTest::gtest_main stereoped_build_flags)
  add_test(NAME ${module}/${name} COMMAND ${target})
  set_tests_properties(${module}/${name} PROPERTIES
      ENVIRONMENT "STEREOPED_DATA_DIR_DEFAULT=${STEREOPED_DATA_DIR}" LABELS ${module})
endfunction()
