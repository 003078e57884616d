# What every program shares outside the wire contract: what it says about its build (--version:
# the project's version, the git revision, the versions of the libraries it was compiled
# against) and where it finds its default files (a checkout's, or the package's).
add_custom_target(myofem_git_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/git_revision.h
          -P ${PROJECT_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/git_revision.h
  COMMENT "git revision")
add_library(myofem_common STATIC build_info.cpp installed_paths.cpp)
add_dependencies(myofem_common myofem_git_revision)
target_include_directories(myofem_common PUBLIC ${PROJECT_SOURCE_DIR}
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR} ${CHOLMOD_INCLUDE_DIR})
target_compile_definitions(myofem_common PRIVATE MYOFEM_VERSION="${PROJECT_VERSION}"
  MYOFEM_INSTALLED_CONFIG_DIR="${MYOFEM_INSTALLED_CONFIG_DIR}"
  MYOFEM_INSTALLED_DATA_DIR="${CMAKE_INSTALL_PREFIX}/${MYOFEM_INSTALLED_DATA_DIR}")
target_link_libraries(myofem_common PRIVATE Eigen3::Eigen CycloneDDS::ddsc)
