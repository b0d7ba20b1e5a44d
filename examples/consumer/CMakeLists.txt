# A separate CMake project that uses an installed armtune:
#   cmake --install build/release --prefix /opt/armtune
#   cmake -S examples/consumer -B build/consumer -DCMAKE_PREFIX_PATH=/opt/armtune
#   cmake --build build/consumer && build/consumer/armtune_consumer configs/default.toml
cmake_minimum_required(VERSION 3.20)
project(armtune_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(armtune CONFIG REQUIRED)
add_executable(armtune_consumer main.cpp)
target_link_libraries(armtune_consumer PRIVATE armtune::armtune)
