# The protobuf schema: scene and scenario files, result summaries, checkpoint headers, wire types.
set(PDSIM_PROTOS scene.proto results.proto wire.proto scenario.proto)
protobuf_generate_cpp(PROTO_SRCS PROTO_HDRS ${PDSIM_PROTOS})
add_library(pdsim_messages STATIC ${PROTO_SRCS} ${PROTO_HDRS})
target_include_directories(pdsim_messages PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(pdsim_messages PUBLIC protobuf::libprotobuf)
set_target_properties(pdsim_messages PROPERTIES POSITION_INDEPENDENT_CODE ON)
