cmake_minimum_required(VERSION 3.22)
project(my_node LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(stereoped 0.1 REQUIRED)                  # -DCMAKE_PREFIX_PATH=/opt/stereoped
find_package(OpenCV 4 REQUIRED COMPONENTS imgcodecs)  # cv::imread, for this example's files
add_executable(my_node my_node.cc)
target_link_libraries(my_node PRIVATE stereoped::stereoped opencv_imgcodecs)
