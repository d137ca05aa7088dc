# The files every pdsim program writes and reads back: checked, atomic writes, checksummed
# frames, the run directory's lock (docs/cosim.md, "Results files").
add_library(pdsim_files STATIC
  checksum.cc
  fd_stream.cc
  atomic_file.cc
  append_file.cc
  framed.cc
  run_directory.cc)
target_include_directories(pdsim_files PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(pdsim_files PRIVATE pdsim_warnings)
