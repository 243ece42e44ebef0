brainshift_test(test_core LABELS unit SOURCES test_tet_mesh.cpp test_atomic_write.cpp test_node_selection.cpp test_image_geometry_check.cpp test_thread_count.cpp test_input_file.cpp LIBS reg_core)
