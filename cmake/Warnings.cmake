# pdsim_warnings(target): the project's warning set, as errors when PDSIM_WERROR is on.
add_library(pdsim_warnings INTERFACE)
target_compile_options(pdsim_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
  -Wold-style-cast -Wcast-align -Woverloaded-virtual -Wconversion -Wno-sign-conversion
  $<$<BOOL:${PDSIM_WERROR}>:-Werror>>
  $<$<COMPILE_LANGUAGE:CUDA>:-Xcompiler=-Wall,-Wextra $<$<BOOL:${PDSIM_WERROR}>:-Werror=all-warnings>>)

if(PDSIM_SANITIZE)
  # One quoted argument, the options separated by ';': a space would split the generator
  # expression into pieces the compiler gets verbatim.
  add_compile_options("$<$<COMPILE_LANGUAGE:CXX,C>:-fsanitize=address,undefined;-fno-omit-frame-pointer;-fno-sanitize-recover=all>")
  add_link_options(-fsanitize=address,undefined)
endif()
