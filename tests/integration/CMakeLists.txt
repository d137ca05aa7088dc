# Integration tests: several processes or services talking over the transport (label integration).
add_subdirectory(transport)
add_subdirectory(cosim)
add_subdirectory(mbdyn)
