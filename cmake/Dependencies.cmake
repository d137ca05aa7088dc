# Every dependency comes from Debian 12 packages (deploy/setup.sh installs them).
find_package(Protobuf REQUIRED)
find_package(spdlog REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)

# Cyclone DDS is needed by the co-simulation services (next issues); report it now.
find_package(CycloneDDS QUIET)
if(CycloneDDS_FOUND)
  message(STATUS "pdsim: Cyclone DDS found (${CycloneDDS_VERSION})")
else()
  message(STATUS "pdsim: Cyclone DDS not found - the DDS services will not be built")
endif()

# The CUDA toolkit is optional: found -> the CUDA backend is built.
set(PDSIM_HAVE_CUDA OFF)
if(PDSIM_CUDA)
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    set(PDSIM_HAVE_CUDA ON)
    # The CUDA backend (next issue) will be built here; the physics headers are ready for nvcc.
    message(STATUS "pdsim: CUDA compiler found (${CMAKE_CUDA_COMPILER}) - no CUDA backend in this version yet, building the CPU backend")
  else()
    message(STATUS "pdsim: no CUDA compiler found - building the CPU backend only")
  endif()
else()
  message(STATUS "pdsim: CUDA backend disabled (PDSIM_CUDA=OFF) - building the CPU backend only")
endif()
