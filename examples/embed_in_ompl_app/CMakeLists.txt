# An ordinary OMPL application built against the installed e2coop package:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<e2coop prefix> && cmake --build build
cmake_minimum_required(VERSION 3.16)
project(embed_in_ompl_app LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(e2coop REQUIRED)
add_executable(embed_in_ompl_app main.cpp)
target_link_libraries(embed_in_ompl_app PRIVATE e2coop::framework)
