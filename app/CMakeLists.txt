add_executable(pivotal main.cpp cli.cpp commands.cpp)
target_link_libraries(pivotal PRIVATE pivotal::models pivotal::analysis pivotal::estimation pivotal::sim pivotal::reports CLI11::CLI11)
pivotal_warnings(pivotal)
install(TARGETS pivotal EXPORT pivotal-app-targets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
