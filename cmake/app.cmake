# app: the cartpend command (the pipeline over every stage library present).
add_library(cp_pipeline STATIC src/pipeline.c)
target_link_libraries(cp_pipeline PUBLIC cp_core)
add_executable(cartpend src/main.c)
target_link_libraries(cartpend PRIVATE cp_pipeline cp_warnings)
