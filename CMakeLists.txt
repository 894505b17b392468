# The compiled core of the `hqp` solver backend (cpp/) and the control cycle's kernels
# (cpp/kernels/), built by scikit-build-core during `pip install`: a C++17 compiler, Eigen
# (headers from the cmeel-eigen wheel) and nanobind.
cmake_minimum_required(VERSION 3.18...3.30)
project(forcectl_native LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)

# nanobind and Eigen come as Python packages of the build environment
execute_process(
  COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
  OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
execute_process(
  COMMAND "${Python_EXECUTABLE}" -c
          "import sys, pathlib; print(next((str(p / 'cmeel.prefix') for p in map(pathlib.Path, sys.path) if (p / 'cmeel.prefix').is_dir()), ''))"
  OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE CMEEL_PREFIX)
find_package(nanobind CONFIG REQUIRED)
find_package(Eigen3 3.4 CONFIG REQUIRED HINTS "${CMEEL_PREFIX}")

nanobind_add_module(_lexqp NB_STATIC cpp/lexqp.cpp cpp/bindings.cpp)
target_link_libraries(_lexqp PRIVATE Eigen3::Eigen)
target_compile_options(_lexqp PRIVATE -O2)
install(TARGETS _lexqp LIBRARY DESTINATION forcectl/solvers)

# the control cycle's kernels (cpp/kernels/): tool state, braking bounds
nanobind_add_module(_kernels NB_STATIC cpp/kernels/bindings.cpp)
target_link_libraries(_kernels PRIVATE Eigen3::Eigen)
# no fused multiply-adds: the plant's step and the kernels round as numpy does
target_compile_options(_kernels PRIVATE -O2 -ffp-contract=off)
install(TARGETS _kernels LIBRARY DESTINATION forcectl)
