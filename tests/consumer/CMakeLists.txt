# A program outside the project that uses the installed package (tests/CMakeLists.txt builds and
# runs it against a `cmake --install` prefix in the build tree): find_package(adaptune) must
# bring every dependency along.
cmake_minimum_required(VERSION 3.25)
project(adaptune_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(adaptune 0.1 REQUIRED)
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE adaptune::models adaptune::data adaptune::identify
                                       adaptune::design)
