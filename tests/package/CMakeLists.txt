# Packaging (issue 9): cmake --install into a temporary prefix, a consumer project built with
# find_package(radar4d) against it, and the installed radar4d run from elsewhere. It builds a
# project of its own with two jobs, beside the other tests.
add_test(NAME package_install COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh ${CMAKE_BINARY_DIR} ${RADAR4D_ROOT})
# COST: started among the first (see radar4d_add_test), not left to run alone at the end.
set_tests_properties(package_install PROPERTIES TIMEOUT 900 COST 15)
