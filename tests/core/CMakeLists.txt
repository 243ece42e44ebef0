brainshift_test(test_core LABELS unit SOURCES test_tet_mesh.cpp test_atomic_write.cpp test_node_selection.cpp LIBS reg_core)
