cmake_minimum_required(VERSION 3.25)
project(pdsim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(PDSIM_WERROR "Treat warnings as errors" ON)
option(PDSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PDSIM_CUDA "Build the CUDA backend when a CUDA compiler is found" ON)

include(cmake/Dependencies.cmake)
include(cmake/Warnings.cmake)

enable_testing()
add_subdirectory(messages)
add_subdirectory(services/dem)
add_subdirectory(tests)
add_subdirectory(bench)
