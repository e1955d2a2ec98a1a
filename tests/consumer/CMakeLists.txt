# Downstream consumer through find_package(flapfe), C and C++.
cmake_minimum_required(VERSION 3.16)
project(flapfe_consumer LANGUAGES C CXX)
find_package(flapfe 0.9 REQUIRED)
add_executable(consumer_c consumer.c)
target_link_libraries(consumer_c PRIVATE flapfe::flapfe)
target_compile_definitions(consumer_c PRIVATE FLAPFE_WINGS="${flapfe_WINGS_DIR}")
add_executable(consumer_cxx consumer.cpp)
target_link_libraries(consumer_cxx PRIVATE flapfe::flapfe)
