add_executable(talus main.cpp)
target_link_libraries(talus PRIVATE talus_app CLI11::CLI11 OpenMP::OpenMP_CXX)
install(TARGETS talus RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
