# What every module uses: SO(3)/SE(3) maps, distributions and their quantiles, constants, the enum
# name table and the options convention. Depends on Eigen alone.
add_library(georeg_core
  distributions.cpp
)
add_library(georeg::core ALIAS georeg_core)
target_include_directories(georeg_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(georeg_core PUBLIC Eigen3::Eigen)
