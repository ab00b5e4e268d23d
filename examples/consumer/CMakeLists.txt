# A program that uses an installed marsatt:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build-consumer
cmake_minimum_required(VERSION 3.25)
project(marsatt_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(marsatt 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE marsatt::marsatt marsatt::studies)
