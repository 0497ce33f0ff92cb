# A tiny downstream project: proves that find_package(coxswain) works from an install prefix.
cmake_minimum_required(VERSION 3.25)
project(coxswain_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(coxswain REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE coxswain::coxswain)
