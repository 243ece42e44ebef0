# OpenMP only so that the test can vary the thread count.
brainshift_test(test_phantom LABELS unit SOURCES test_phantom.cpp LIBS reg_phantom OpenMP::OpenMP_CXX)
