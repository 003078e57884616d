add_subdirectory(core)
add_subdirectory(runtime)
add_subdirectory(io)
add_subdirectory(myofemd)
