# A project outside the tree that uses the installed partitioner through find_package.
cmake_minimum_required(VERSION 3.20)
project(install_consumer LANGUAGES CXX)
find_package(hgpartitioner REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE pvr::partitioner)
