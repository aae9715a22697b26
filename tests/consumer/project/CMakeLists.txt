cmake_minimum_required(VERSION 3.25)
project(ampc_consumer LANGUAGES CXX)

if(AMPC_CONSUMER_MODE STREQUAL "find_package")
  find_package(ampc CONFIG REQUIRED COMPONENTS sim)
else()
  add_subdirectory(${AMPC_SOURCE_DIR} ampc)
endif()

add_executable(ampc_consumer main.cpp)
target_link_libraries(ampc_consumer PRIVATE ampc::ampc)
# ampc's headers must stay warning-free in a strict user project. (GCC 12's maybe-uninitialized
# false positives on Eigen's vectorized loads are silenced as in ampc's own targets.)
target_compile_options(ampc_consumer PRIVATE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror
  $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
