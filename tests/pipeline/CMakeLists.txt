brainshift_test(test_pipeline LABELS unit SOURCES test_scene.cpp test_json_reader.cpp test_result_fields.cpp test_contact.cpp test_explicit_scene.cpp test_intraop_evidence.cpp test_label_roles.cpp LIBS reg_pipeline)
# Solver cross-check on the phantom craniotomy (meshing + Newton + DR: tens of seconds).
brainshift_test(test_pipeline_slow LABELS slow SOURCES test_craniotomy_solvers.cpp LIBS reg_pipeline reg_phantom_io)
# The registration job on the 2 mm phantom with an 8 mm mesh (a few seconds per case).
brainshift_test(test_register_job LABELS physics SOURCES test_register_job.cpp LIBS reg_pipeline reg_phantom_io)
# Accuracy against the default synthetic case's truth (generating the case takes minutes).
brainshift_test(test_register_synthetic LABELS slow SOURCES test_register_synthetic.cpp LIBS reg_pipeline reg_intraop reg_phantom_io)
# Output sets as one unit: its own process, as its fault-injection test forks and kills.
brainshift_test(test_output_staging LABELS stability SOURCES test_output_staging.cpp LIBS reg_pipeline)
