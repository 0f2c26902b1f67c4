# A project that uses an installed smctune:
#   cmake --install build --prefix P
#   cmake -S examples/consumer -B consumer-build -DCMAKE_PREFIX_PATH=P && cmake --build consumer-build
#   ./consumer-build/smctune_consumer      # prints "ise=<value> iae=<value>"
cmake_minimum_required(VERSION 3.25)
project(smctune_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(smctune 0.1 CONFIG REQUIRED)
message(STATUS "smctune ${smctune_VERSION} from ${smctune_DIR}")

add_executable(smctune_consumer main.cpp)
target_link_libraries(smctune_consumer PRIVATE smctune::objectives)
