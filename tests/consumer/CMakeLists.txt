# An out-of-tree consumer of the installed phasespace package (tests/CMakeLists.txt's
# ConsumerOfTheInstalledPackage installs phasespace into a prefix, configures this project
# against it, builds it and runs its tests): the library, the GoogleTest matcher and
# phasespace_add_golden_test.
cmake_minimum_required(VERSION 3.25)
project(phasespace_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Phasespace 0.1 REQUIRED)
find_package(GTest REQUIRED)
enable_testing()

add_executable(consumer_tests consumer_test.cpp)
target_link_libraries(consumer_tests PRIVATE phasespace::golden phasespace::compare
                      GTest::gmock GTest::gtest_main)
target_compile_definitions(consumer_tests PRIVATE
                           CONSUMER_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
include(GoogleTest)
gtest_discover_tests(consumer_tests)

# the installed executable runs a manifest (one command case that copies the baseline)
phasespace_add_golden_test(consumer_golden manifest.toml)
