brainshift_test(test_pipeline LABELS unit SOURCES test_scene.cpp LIBS reg_pipeline)
