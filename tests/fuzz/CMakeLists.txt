# libFuzzer harnesses for every reader of user files (tools/fuzz builds and runs them; its
# header says how). Built only with -DBRAINSHIFT_FUZZ=ON and clang: the
# project's code is instrumented (fuzzer-no-link, ASan, UBSan) by the top-level options, the
# harness executables add libFuzzer's main. Each harness compiles the reader sources it needs,
# so that the fuzz build never compiles the CGAL mesher.
set(LIBREG ${PROJECT_SOURCE_DIR}/libreg)

function(brainshift_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp ${F_SOURCES})
  target_include_directories(${name} PRIVATE ${LIBREG})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  brainshift_target_defaults(${name})
endfunction()

brainshift_fuzzer(fuzz_image_reader LIBS reg_image)
brainshift_fuzzer(fuzz_surface_reader
  SOURCES ${LIBREG}/mesh/surface_io.cpp ${LIBREG}/mesh/legacy_vtk_reader.cpp
  LIBS reg_core VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOLegacy VTK::IOGeometry VTK::FiltersCore)
brainshift_fuzzer(fuzz_markups_reader
  SOURCES ${LIBREG}/report/markups_io.cpp
  LIBS reg_core nlohmann_json::nlohmann_json)
brainshift_fuzzer(fuzz_table_reader LIBS reg_image)
brainshift_fuzzer(fuzz_scene
  SOURCES ${LIBREG}/pipeline/scene.cpp ${LIBREG}/pipeline/json_reader.cpp
          ${LIBREG}/pipeline/registration_scene.cpp ${LIBREG}/pipeline/solver_run.cpp
          ${LIBREG}/pipeline/label_roles.cpp
          ${LIBREG}/report/tsv_table.cpp
  LIBS reg_core reg_materials reg_fem reg_image nlohmann_json::nlohmann_json)
