# Every dependency comes from Debian 12 packages (deploy/setup.sh installs them).
find_package(Protobuf REQUIRED)
find_package(spdlog REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)

# Cyclone DDS (C API, Debian's 0.10) carries the co-simulation's messages (services/transport).
find_package(CycloneDDS REQUIRED)
message(STATUS "pdsim: Cyclone DDS found (${CycloneDDS_VERSION})")
# OpenSSL's libcrypto: the HMAC-SHA256 every envelope of a run carries (services/transport).
find_package(OpenSSL REQUIRED)

# The CUDA toolkit is optional: found -> the CUDA backend is built (CI compiles it; it runs
# where a card is). Configure for the card you run on: -DCMAKE_CUDA_ARCHITECTURES=90 (H100/H200).
set(PDSIM_HAVE_CUDA OFF)
if(PDSIM_CUDA AND PDSIM_SANITIZE)
  message(STATUS "pdsim: sanitizer build - the CUDA backend is left out (ASan does not cover device code)")
elseif(PDSIM_CUDA)
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
      set(CMAKE_CUDA_ARCHITECTURES 90)
    endif()
    enable_language(CUDA)
    find_package(CUDAToolkit REQUIRED)
    set(PDSIM_HAVE_CUDA ON)
    message(STATUS "pdsim: CUDA backend built with ${CMAKE_CUDA_COMPILER} for sm_${CMAKE_CUDA_ARCHITECTURES}")
  else()
    message(STATUS "pdsim: no CUDA compiler found - building the CPU backend only")
  endif()
else()
  message(STATUS "pdsim: CUDA backend disabled (PDSIM_CUDA=OFF) - building the CPU backend only")
endif()
