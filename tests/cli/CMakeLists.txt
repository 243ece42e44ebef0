# Runs the installed-style `brainshift` binary: exit codes, messages, files written or not.
brainshift_test(test_cli LABELS unit SOURCES test_cli.cpp LIBS reg_image)
target_compile_definitions(test_cli PRIVATE BRAINSHIFT_BIN="$<TARGET_FILE:brainshift>")
add_dependencies(test_cli brainshift)
