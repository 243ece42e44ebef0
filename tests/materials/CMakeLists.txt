brainshift_test(test_materials LABELS physics
  SOURCES test_bimodular.cpp test_fast_math.cpp test_linear_elastic.cpp test_material.cpp
          test_neo_hookean.cpp test_ogden.cpp test_ogden_kernel.cpp test_ogden_viscoelastic.cpp
          test_spectral_function.cpp test_uniaxial.cpp
  LIBS reg_materials)
