# rockfem: the deal.II finite-element reference of the prism (see fem_reference/README.md).
find_package(deal.II 9.4 QUIET HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
if(NOT deal.II_FOUND)
  message(FATAL_ERROR "rockdem: deal.II 9.4 not found. Install the Debian package 'libdeal.ii-dev', "
                      "run bash scripts/install-deps.sh, or configure with -DROCKDEM_WITH_FEM=OFF")
endif()
