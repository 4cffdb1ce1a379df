# A program using scan2bim as a library, built against the installed package:
#   cmake -S samples/cpp_api -B build-sample -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.20)
project(scan2bim_cpp_api LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(scan2bim 0.1 REQUIRED)

add_executable(convert_cloud main.cc)
target_link_libraries(convert_cloud PRIVATE scan2bim::pipeline)
