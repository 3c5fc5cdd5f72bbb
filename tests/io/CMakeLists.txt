talus_add_test(test_io SOURCES test_case_reader.cpp test_read_blocks.cpp test_results.cpp test_output_files.cpp LIBS talus_io)
talus_add_test(test_io_checkpoint SOURCES test_checkpoint_file.cpp LIBS talus_io)
