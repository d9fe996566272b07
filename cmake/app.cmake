# app: the cartpend command.
add_executable(cartpend src/main.c)
target_link_libraries(cartpend PRIVATE cp_core cp_warnings)
