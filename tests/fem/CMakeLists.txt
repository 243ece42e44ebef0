brainshift_test(test_fem LABELS physics
  SOURCES test_box_mesh.cpp test_dynamic_relaxation.cpp test_element_schedule.cpp test_internal_force.cpp
          test_newton_solver.cpp test_quadratic_tet_mesh.cpp test_contact.cpp test_explicit_dynamics.cpp test_surface_load.cpp
          test_tangent_stiffness.cpp test_viscoelastic_state.cpp test_smoothed_surface.cpp
          test_sparse_cholesky.cpp test_relaxation_error_bound.cpp test_augmented_lagrangian_contact.cpp
          test_fictitious_masses.cpp
  LIBS reg_fem)
# Refinement studies and sweeps (minutes on reference BLAS).
brainshift_test(test_fem_slow LABELS slow
  SOURCES test_convergence_order.cpp test_locking.cpp test_uniaxial_sweep.cpp
  LIBS reg_fem)
