# A project outside the tree that uses the installed libraries through find_package(pvr).
cmake_minimum_required(VERSION 3.20)
project(install_consumer LANGUAGES CXX)
find_package(pvr REQUIRED COMPONENTS partitioner renderer)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE pvr::partitioner pvr::renderer)
