# A program that embeds stereoped through its installed CMake package:
#   cmake -S examples/embed -B build/embed -DCMAKE_PREFIX_PATH=/path/to/prefix
#   cmake --build build/embed && build/embed/embed_example SEQUENCE_DIR CALIB_FILE
cmake_minimum_required(VERSION 3.22)
project(stereoped_embed_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(stereoped 0.1 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs)
add_executable(embed_example embed_example.cc)
target_link_libraries(embed_example PRIVATE stereoped::stereoped opencv_imgcodecs)
