# A project outside h2vtol's build that uses an installed h2vtol through its package config
# (run by the ctest install_find_package_consumer, see tests/consumer/run_consumer.cmake):
#   cmake -S tests/consumer -B <dir> -DCMAKE_PREFIX_PATH=<h2vtol install prefix>
cmake_minimum_required(VERSION 3.25)
project(h2vtol_consumer LANGUAGES CXX)

find_package(h2vtol 0.1 REQUIRED CONFIG)
message(STATUS "h2vtol ${h2vtol_VERSION} from ${h2vtol_DIR}")

add_executable(h2vtol_consumer main.cpp)
target_link_libraries(h2vtol_consumer PRIVATE h2vtol::engine)
