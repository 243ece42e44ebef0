brainshift_test(test_mesh LABELS unit
  SOURCES test_mesh_quality.cpp test_mesh_io.cpp test_surface_io.cpp test_legacy_vtk_reader.cpp test_surface_mesher.cpp test_image_mesher.cpp
          test_rigid_surface.cpp test_harmonic_fill.cpp test_surface_smoothing.cpp test_tet_count_estimate.cpp
  LIBS reg_mesh VTK::CommonCore VTK::CommonDataModel VTK::IOLegacy)
# The default phantom meshed at 3 mm, identity and tilted grids (~10 s each).
brainshift_test(test_mesh_phantom LABELS slow
  SOURCES test_mesh_phantom.cpp
  LIBS reg_mesh reg_phantom)
