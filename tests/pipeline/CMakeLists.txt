brainshift_test(test_pipeline LABELS unit SOURCES test_scene.cpp test_result_fields.cpp test_contact.cpp LIBS reg_pipeline)
