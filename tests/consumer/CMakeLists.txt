# SPDX-License-Identifier: MIT
# A project of a libdda user: it finds the installed engine with find_package(dda) and links
# dda::dda and the scenes beside it, dda::scenes (tests/consumer/run.sh installs and builds this).

cmake_minimum_required(VERSION 3.20)
project(dda_consumer LANGUAGES CXX)
find_package(dda 0.1 REQUIRED)
add_executable(slide slide.cpp)
target_link_libraries(slide PRIVATE dda::dda dda::scenes)
