# A project outside Throng that uses its installed package.
cmake_minimum_required(VERSION 3.25)
project(ThrongConsumer LANGUAGES CXX)
find_package(Throng REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE throng::crowd)
