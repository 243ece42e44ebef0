# OpenMP only so that the test can vary the thread count.
brainshift_test(test_phantom LABELS unit SOURCES test_phantom.cpp LIBS reg_phantom OpenMP::OpenMP_CXX)
brainshift_test(test_intraop_options LABELS unit SOURCES test_intraop_options.cpp LIBS reg_intraop)
brainshift_test(test_intraop_case LABELS slow SOURCES test_intraop_case.cpp LIBS reg_intraop)
brainshift_test(test_manifold_surface LABELS unit SOURCES test_manifold_surface.cpp LIBS reg_intraop)
