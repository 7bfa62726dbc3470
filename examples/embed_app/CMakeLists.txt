add_executable(mcdt_embed_example main.cpp)
target_link_libraries(mcdt_embed_example PRIVATE mcdt::sdk)
