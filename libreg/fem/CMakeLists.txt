# Finite-element core: Total Lagrangian tets, dynamic relaxation and Newton solvers.
# Eigen + OpenMP + CHOLMOD only (no ITK/VTK/CGAL).
#
# SuiteSparse 5.12 (Debian libsuitesparse-dev) ships no CMake config: find CHOLMOD by hand.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY NAMES cholmod)
find_library(SUITESPARSE_CONFIG_LIBRARY NAMES suitesparseconfig)
if(CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY AND SUITESPARSE_CONFIG_LIBRARY)
  set(BRAINSHIFT_HAVE_CHOLMOD ON)
  message(STATUS "fem: CHOLMOD found: ${CHOLMOD_LIBRARY}")
else()
  set(BRAINSHIFT_HAVE_CHOLMOD OFF)
  message(STATUS "fem: CHOLMOD not found; Newton uses Eigen::SimplicialLDLT")
endif()

add_library(reg_fem STATIC
  augmented_lagrangian_contact.cpp
  boundary_conditions.cpp
  contact.cpp
  box_mesh.cpp
  dynamic_relaxation.cpp
  element_schedule.cpp
  element_tangent.cpp
  explicit_dynamics.cpp
  fe_model.cpp
  fictitious_masses.cpp
  internal_force.cpp
  newton_linear_system.cpp
  newton_solver.cpp
  quadratic_tet_mesh.cpp
  relaxation_error_bound.cpp
  rest_stiffness_diagonal.cpp
  smoothed_surface.cpp
  solve_report.cpp
  sparse_cholesky.cpp
  strain_energy.cpp
  surface_load.cpp
  tangent_stiffness.cpp
  tet_shape.cpp
  viscoelastic_state.cpp)
target_include_directories(reg_fem PUBLIC ${PROJECT_SOURCE_DIR}/libreg)
target_link_libraries(reg_fem PUBLIC reg_core reg_materials Eigen3::Eigen OpenMP::OpenMP_CXX)
if(BRAINSHIFT_HAVE_CHOLMOD)
  target_include_directories(reg_fem SYSTEM PRIVATE ${CHOLMOD_INCLUDE_DIR})
  target_link_libraries(reg_fem PRIVATE ${CHOLMOD_LIBRARY} ${SUITESPARSE_CONFIG_LIBRARY})
  target_compile_definitions(reg_fem PUBLIC BRAINSHIFT_HAVE_CHOLMOD=1)  # PUBLIC: tests of CHOLMOD-only behaviour
endif()
# Full-width AVX-512 for the element loops where the CPU has it (GCC defaults to 256 bits).
target_compile_options(reg_fem PRIVATE $<$<BOOL:${BRAINSHIFT_NATIVE}>:-mprefer-vector-width=512>)
brainshift_target_defaults(reg_fem)
