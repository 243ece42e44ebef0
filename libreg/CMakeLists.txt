# One target per layer; dependencies point one way (DESIGN.md §5):
#   core → image, mesh → materials → fem → warp → report → pipeline
# core, materials and fem need only Eigen; ITK stays in image, CGAL/TetGen/VTK in mesh.
foreach(layer core image mesh materials fem warp report pipeline)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
