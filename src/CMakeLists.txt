# The gouge library: every stage of the data flow (DESIGN.md section 2) in one static library.
file(GLOB_RECURSE GOUGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gouge/*.cpp)
add_library(gouge_lib STATIC ${GOUGE_SOURCES})
target_include_directories(gouge_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(gouge_lib SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS} ${GMSH_INCLUDE_DIR} ${CLI11_INCLUDE_DIR})
target_link_libraries(gouge_lib PUBLIC gouge_options OpenMP::OpenMP_CXX fmt::fmt spdlog::spdlog
                      tomlplusplus::tomlplusplus ${HDF5_C_LIBRARIES} ${GMSH_LIBRARY})
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/gouge/core/version.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/gouge/core/version.hpp @ONLY)
