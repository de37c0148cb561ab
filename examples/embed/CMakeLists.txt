# A program that embeds tethys, built against an installed copy:
#   cmake --install build --prefix /some/prefix
#   cmake -S examples/embed -B build-embed -DCMAKE_PREFIX_PATH=/some/prefix && cmake --build build-embed
#   build-embed/embed_controller scenarios/stss-3body-stationkeeping.yaml
cmake_minimum_required(VERSION 3.22)
project(tethys_embed_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(tethys 0.1 CONFIG REQUIRED)
add_executable(embed_controller embed_controller.cpp)
target_link_libraries(embed_controller PRIVATE tethys::tethys)
