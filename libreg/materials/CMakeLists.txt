# Constitutive models: small value types with pure functions (energy, S, tangent). Eigen only.
add_library(reg_materials STATIC
  bimodular.cpp
  isochoric_split.cpp
  linear_elastic.cpp
  material.cpp
  neo_hookean.cpp
  ogden.cpp
  ogden_viscoelastic.cpp
  spectral_function.cpp
  uniaxial.cpp)
target_include_directories(reg_materials PUBLIC ${PROJECT_SOURCE_DIR}/libreg)
target_link_libraries(reg_materials PUBLIC Eigen3::Eigen)
# sqrt without errno so that the inline hot-loop stress functions vectorise.
target_compile_options(reg_materials PUBLIC -fno-math-errno)
brainshift_target_defaults(reg_materials)
