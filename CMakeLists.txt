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

# Warnings on for every target of ours.
function(brainshift_target_defaults target)
  # GCC 12 reports false -Wmaybe-uninitialized inside Eigen's AVX-512 kernels (-march=native).
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local
    $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized> $<$<CONFIG:Release>:-O3>)
  if(BRAINSHIFT_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
endfunction()

add_subdirectory(libreg)
add_subdirectory(data-synthetic)
add_subdirectory(tools)


if(BRAINSHIFT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
