# Teaching examples: each runs alone and explains itself (examples/README.md).
add_executable(example_corridor corridor/corridor.cpp)
target_link_libraries(example_corridor PRIVATE gdcbf::tabular fmt::fmt gdcbf_warnings)
