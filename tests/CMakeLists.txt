include(GoogleTest)
# brainshift_test(NAME LABELS <labels> SOURCES <files> LIBS <targets>)
# One executable per layer; every test carries CTest labels (unit, physics, slow, ...).
function(brainshift_test name)
  cmake_parse_arguments(T "" "" "LABELS;SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    BRAINSHIFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  brainshift_target_defaults(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

foreach(dir core image mesh phantom materials fem warp report pipeline cli stability bench_metrics)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
