cmake_minimum_required(VERSION 3.25)
project(the_sean_bench VERSION 0.1.0 LANGUAGES C CXX)

# ---------------------------------------------------------------------------
# Build options (prefixed TSB_, portable defaults; see DEVELOPERS.md).
# ---------------------------------------------------------------------------
option(TSB_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TSB_BUILD_BENCHMARKS "Build the Google Benchmark kernels" ON)
option(TSB_WERROR "Treat warnings as errors" OFF)
option(TSB_NATIVE_ARCH "Compile with -march=native (results are then not comparable across machines)" OFF)
option(TSB_ENABLE_ASAN "Build with AddressSanitizer" OFF)
option(TSB_ENABLE_FUZZERS "Build libFuzzer targets (needs clang)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Release: -O2 rather than CMake's -O3, and no -march=native, so that results are bit-identical
# across the x86-64 machines we compare on.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

# -ffp-contract=off: no multiply-add is fused anywhere, also not in the functions compiled for a wider
# ISA (target("avx2"), target("avx512f")), so those give the baseline build's values bit for bit.
add_compile_options(-Wall -Wextra -Wno-unused-parameter -ffp-contract=off)
if(TSB_WERROR)
  add_compile_options(-Werror)
endif()
if(TSB_NATIVE_ARCH)
  add_compile_options(-march=native)
endif()
if(TSB_ENABLE_ASAN)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# Eigen must not spawn its own threads (determinism, we schedule work ourselves); uninitialised
# Eigen matrices are NaN in debug builds so that forgotten initialisation shows up in tests.
add_compile_definitions(EIGEN_DONT_PARALLELIZE $<$<CONFIG:Debug>:EIGEN_INITIALIZE_MATRICES_BY_NAN>)

# ---------------------------------------------------------------------------
# Dependencies: the field's own, as Debian 12 packages them (scripts/install_deps.sh).
# ---------------------------------------------------------------------------
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# No imgcodecs: Debian's build links it against GDAL, poppler, GDCM, ... (~140 libraries, 45 MB of
# resident memory and 0.16 s at every start). PNG overlays are written with libpng instead.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d)
find_package(PNG REQUIRED)
find_package(Ceres REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)

add_library(tsb_opencv INTERFACE)
target_include_directories(tsb_opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(tsb_opencv INTERFACE ${OpenCV_LIBS})
add_library(tsb::opencv ALIAS tsb_opencv)

add_library(tsb_hdf5 INTERFACE)
target_include_directories(tsb_hdf5 SYSTEM INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(tsb_hdf5 INTERFACE ${HDF5_C_LIBRARIES})
target_compile_definitions(tsb_hdf5 INTERFACE ${HDF5_DEFINITIONS})
add_library(tsb::hdf5 ALIAS tsb_hdf5)

# Path of the shared real calibration / trajectory data (../shared/data beside the checkout).
get_filename_component(TSB_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" ABSOLUTE)
set(TSB_SHARED_DATA_DIR "${TSB_SHARED_DATA_DIR}" CACHE PATH "Directory of ../shared/data")

# ---------------------------------------------------------------------------
# Helper: one library per layer. tsb_add_layer(<layer> SRCS ... DEPS ...)
# creates target tsb_<layer> with alias tsb::<layer>.
# ---------------------------------------------------------------------------
function(tsb_add_layer name)
  cmake_parse_arguments(ARG "" "" "SRCS;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(tsb_${name} STATIC ${ARG_SRCS})
  add_library(tsb::${name} ALIAS tsb_${name})
  target_include_directories(tsb_${name} PUBLIC ${CMAKE_SOURCE_DIR}/include)
  target_link_libraries(tsb_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  target_compile_definitions(tsb_${name} PRIVATE TSB_VERSION="${PROJECT_VERSION}")
endfunction()

add_subdirectory(src/util)
add_subdirectory(src/geometry)
add_subdirectory(src/events)
add_subdirectory(src/representation)
add_subdirectory(src/mapping)
add_subdirectory(src/tracking)
add_subdirectory(src/trigger)
add_subdirectory(src/pipeline)
add_subdirectory(src/eval)
add_subdirectory(apps)

if(TSB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(TSB_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests/benchmarks)
endif()
