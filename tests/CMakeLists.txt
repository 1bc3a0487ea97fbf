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
  # CTest runs two tests at a time on the 2-core CI machine: one OpenMP thread each (a test that
  # measures thread independence sets its own count), so that the suite does not oversubscribe.
  # The long tests that keep two cores busy (two threads, or two processes) have a test suite name
  # ending in "OnTwoCores": they claim both of CTest's slots and run alone. Two such runs side by
  # side slowed each other twentyfold (OpenMP threads spinning at barriers on a shared core).
  gtest_discover_tests(${kind}_tests TEST_FILTER "-*OnTwoCores.*"
                       PROPERTIES LABELS ${kind} ENVIRONMENT OMP_NUM_THREADS=1 DISCOVERY_TIMEOUT 60)
  gtest_discover_tests(${kind}_tests TEST_FILTER "*OnTwoCores.*"
                       PROPERTIES LABELS ${kind} ENVIRONMENT OMP_NUM_THREADS=1 PROCESSORS 2 DISCOVERY_TIMEOUT 60)
endfunction()

gouge_test_suite(unit)
gouge_test_suite(verification)
gouge_test_suite(e2e)

# The Python tests (python/tests, pytest under GOUGE_PYTHON): analysis outputs against numpy/scipy
# and gouge-figures. Any non-zero pytest status fails the test, exit code 5 ("no tests collected")
# included. The gouge-figures launcher is also placed next to the gouge program.
add_test(NAME python_tests
         COMMAND ${CMAKE_COMMAND} -E env GOUGE_BINARY=$<TARGET_FILE:gouge> PYTHONPATH=${PROJECT_SOURCE_DIR}/python
                 MPLBACKEND=Agg ${GOUGE_PYTHON} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
set_tests_properties(python_tests PROPERTIES LABELS python)
set(GOUGE_PYTHON_DIR ${PROJECT_SOURCE_DIR}/python)
configure_file(${PROJECT_SOURCE_DIR}/python/gouge-figures ${CMAKE_BINARY_DIR}/gouge-figures @ONLY)
