# A project outside gdcbf that uses the installed package, as a user's would.
cmake_minimum_required(VERSION 3.25)
project(gdcbf_consumer LANGUAGES CXX)
find_package(gdcbf 0.2 REQUIRED)
add_executable(gdcbf_consumer main.cpp)
target_link_libraries(gdcbf_consumer PRIVATE gdcbf::tabular gdcbf::neural)
