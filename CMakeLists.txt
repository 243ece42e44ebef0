cmake_minimum_required(VERSION 3.25)
# C is enabled as well as CXX: ITK's HDF5 configuration checks need a C compiler.
project(brainshift VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(BRAINSHIFT_NATIVE "Optimise for the building machine's CPU (-march=native)" ON)
option(BRAINSHIFT_BUILD_TESTS "Build the GoogleTest suite" ON)
# tools/test --sanitize: every target of ours with AddressSanitizer and UndefinedBehaviorSanitizer;
# any report aborts the test that made it. Pointer-overflow reports are recoverable so that
# tests/fuzz/ubsan.supp can suppress the one inside ITK's headers (a suppression cannot stop an
# unrecoverable handler); UBSAN_OPTIONS=halt_on_error=1 still aborts on every other one.
option(BRAINSHIFT_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(BRAINSHIFT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fsanitize-recover=pointer-overflow
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
# tools/fuzz: libFuzzer harnesses of the readers (tests/fuzz), with clang; the rest of the
# project's code they link is instrumented for coverage and checked by ASan and UBSan.
option(BRAINSHIFT_FUZZ "Build the libFuzzer harnesses (clang only)" OFF)
if(BRAINSHIFT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BRAINSHIFT_FUZZ needs clang (CXX=clang++): libFuzzer is clang's")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fsanitize-recover=pointer-overflow -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- dependencies: Debian 12 packages only ----
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(CGAL 5.5 REQUIRED)
find_package(ITK 5.2 REQUIRED COMPONENTS
  ITKCommon ITKIOImageBase ITKIONRRD ITKIONIFTI ITKIOMeta ITKThresholding ITKSmoothing
  ITKImageIntensity
  ITKIOPNG ITKLabelMap ITKDistanceMap ITKImageStatistics ITKImageGrid  # report layer
  ITKDisplacementField ITKIOTransformBase ITKIOTransformHDF5)  # warp layer
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel FiltersCore IOXML IOLegacy IOGeometry)
# TetGen 1.5 (libtet1.5-dev) ships no CMake config: header tetgen.h, library libtet.
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
find_library(TETGEN_LIBRARY NAMES tet REQUIRED)
add_library(TetGen::tet UNKNOWN IMPORTED)
set_target_properties(TetGen::tet PROPERTIES
  IMPORTED_LOCATION "${TETGEN_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${TETGEN_INCLUDE_DIR}"
  INTERFACE_COMPILE_DEFINITIONS TETLIBRARY)

# ITK as an interface target, kept to the image layer (its include dirs are SYSTEM so
# our warnings stay ours).
# Debian's ITK bundles Eigen 3.3.9 (<itkeigen/Eigen/…>); mixing it with Debian's Eigen 3.4,
# which the rest of the project uses, in one translation unit breaks the build. ITK's
# headers use Eigen only inline, so point them at the system Eigen instead.
add_library(brainshift_itk INTERFACE)
target_include_directories(brainshift_itk SYSTEM INTERFACE ${ITK_INCLUDE_DIRS})
target_compile_definitions(brainshift_itk INTERFACE ITK_USE_SYSTEM_EIGEN)
target_link_libraries(brainshift_itk INTERFACE ${ITK_LIBRARIES})
if(BRAINSHIFT_FUZZ)  # ITK's headers accept only GCC: see tests/fuzz/itk_clang/itk_as_gcc.h
  target_compile_options(brainshift_itk INTERFACE -Wno-builtin-macro-redefined
                         "SHELL:-include ${PROJECT_SOURCE_DIR}/tests/fuzz/itk_clang/itk_as_gcc.h")
endif()

# Warnings on for every target of ours.
function(brainshift_target_defaults target)
  # GCC 12 reports false -Wmaybe-uninitialized inside Eigen's AVX-512 kernels (-march=native).
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic
    $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local -Wno-maybe-uninitialized>
    $<$<CXX_COMPILER_ID:Clang>:-Wshadow-uncaptured-local> $<$<CONFIG:Release>:-O3>)
  if(BRAINSHIFT_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
endfunction()

add_subdirectory(libreg)
add_subdirectory(data-synthetic)
add_subdirectory(tools)


if(BRAINSHIFT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(BRAINSHIFT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
