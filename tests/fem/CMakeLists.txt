brainshift_test(test_fem LABELS physics
  SOURCES test_box_mesh.cpp test_dynamic_relaxation.cpp test_element_schedule.cpp test_internal_force.cpp
          test_newton_solver.cpp test_quadratic_tet_mesh.cpp test_tangent_stiffness.cpp
  LIBS reg_fem)
