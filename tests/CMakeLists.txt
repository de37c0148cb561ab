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
  set_tests_properties(${t} PROPERTIES LABELS unit)
endforeach()

# Formatting is enforced: every tracked C++ file must be clang-format clean.
find_program(CLANG_FORMAT_EXE NAMES clang-format clang-format-14)
if(CLANG_FORMAT_EXE)
  file(GLOB_RECURSE TETHYS_FORMAT_FILES ${PROJECT_SOURCE_DIR}/src/*.cpp ${PROJECT_SOURCE_DIR}/src/*.hpp
       ${PROJECT_SOURCE_DIR}/include/*.hpp ${PROJECT_SOURCE_DIR}/apps/*.cpp ${PROJECT_SOURCE_DIR}/tests/*.cpp
       ${PROJECT_SOURCE_DIR}/tests/*.hpp ${PROJECT_SOURCE_DIR}/bench/*.cpp)
  add_test(NAME format_check COMMAND ${CLANG_FORMAT_EXE} --dry-run --Werror ${TETHYS_FORMAT_FILES})
endif()
