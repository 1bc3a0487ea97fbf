find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test kind; every TEST becomes a CTest test with the kind as its label.
function(gouge_test_suite kind)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${kind}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${kind}_tests ${sources})
  target_link_libraries(${kind}_tests PRIVATE gouge_lib GTest::gtest GTest::gtest_main)
  target_compile_definitions(${kind}_tests PRIVATE GOUGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             GOUGE_BINARY="$<TARGET_FILE:gouge>" GOUGE_PYTHON="${GOUGE_PYTHON}")
  gtest_discover_tests(${kind}_tests PROPERTIES LABELS ${kind} DISCOVERY_TIMEOUT 60)
endfunction()

gouge_test_suite(unit)
gouge_test_suite(verification)
gouge_test_suite(e2e)
