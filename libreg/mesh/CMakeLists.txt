# CGAL Mesh_3 is slow to compile (~20 s, ~2.3 GiB): it lives in image_mesher.cpp alone.
# ITK is needed there too: CGAL smooths label weights with ITK Gaussian filters.
add_library(reg_mesh STATIC
  image_mesher.cpp
  rigid_surface_aabb.cpp
  surface_projection.cpp
  surface_smoothing.cpp
  tet_count_estimate.cpp
  harmonic_fill.cpp
  label_surface.cpp
  legacy_vtk_reader.cpp
  surface_io.cpp
  surface_mesher.cpp
  mesh_quality.cpp
  mesh_io.cpp)
target_link_libraries(reg_mesh PUBLIC reg_core
  PRIVATE CGAL::CGAL brainshift_itk TetGen::tet VTK::CommonCore VTK::CommonDataModel VTK::IOXML
          VTK::IOLegacy VTK::IOGeometry VTK::FiltersCore)
brainshift_target_defaults(reg_mesh)
