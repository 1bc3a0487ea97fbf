# The gouge library: every stage of the data flow (DESIGN.md section 2) in one static library.
file(GLOB_RECURSE GOUGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gouge/*.cpp)
add_library(gouge_lib STATIC ${GOUGE_SOURCES})
# The element kernels and the integrator are compiled without floating-point contraction (no
# fused multiply-add where the compiler chooses): their SIMD and scalar forms then round alike, so
# that a vectorised or restructured kernel can be checked bit for bit against the code before it
# (docs/performance.md).
set_source_files_properties(gouge/element/cst.cpp gouge/element/composite.cpp gouge/solver/stepper.cpp
                            PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_include_directories(gouge_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(gouge_lib SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS} ${GMSH_INCLUDE_DIR} ${CLI11_INCLUDE_DIR})
target_link_libraries(gouge_lib PUBLIC gouge_options OpenMP::OpenMP_CXX fmt::fmt spdlog::spdlog
                      tomlplusplus::tomlplusplus ${HDF5_C_LIBRARIES} ${GMSH_LIBRARY})
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/gouge/core/version.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/gouge/core/version.hpp @ONLY)
