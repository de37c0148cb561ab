find_package(GTest CONFIG REQUIRED)

add_library(tethys_test_support STATIC support/dense_reference.cpp support/random_chain.cpp
  support/paper_systems.cpp)
target_link_libraries(tethys_test_support PUBLIC tethys::tethys)

set(TETHYS_UNIT_TESTS
  chain_solve_test
  mass_matrix_test
  conservation_test
)
foreach(t ${TETHYS_UNIT_TESTS})
  add_executable(${t} unit/${t}.cpp)
  target_link_libraries(${t} PRIVATE tethys_test_support GTest::gtest_main)
  add_test(NAME ${t} COMMAND ${t})
endforeach()
