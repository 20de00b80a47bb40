cmake_minimum_required(VERSION 3.25)
# C is enabled because Debian's VTK 9.1 config looks up MPI::MPI_C.
project(meshlit VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MESHLIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MESHLIT_FUZZ "Build the libFuzzer targets (clang; implies the sanitizers)" OFF)
if(MESHLIT_FUZZ)
  set(MESHLIT_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(MESHLIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings for meshlit's own targets; third-party headers come in as SYSTEM includes.
add_library(meshlit_warnings INTERFACE)
target_compile_options(meshlit_warnings INTERFACE -Wall -Wextra
  # GCC 12 flags OpenMesh's VectorT default constructor (deliberately uninitialized, in
  # OpenMesh's own Property::push_back) as maybe-uninitialized from every instantiation.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)

find_package(OpenMesh REQUIRED)
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel IOXML IOLegacy IOPLY IOGeometry IOImage FiltersCore
  RenderingCore RenderingOpenGL2 InteractionStyle GUISupportQt FiltersSources
  ChartsCore ViewsContext2D RenderingContextOpenGL2 RenderingFreeType)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(PNG REQUIRED)  # lighting/vtk_image.cpp encodes the renders itself

add_subdirectory(meshio)
add_subdirectory(lighting)
if(NOT MESHLIT_FUZZ)  # a fuzz build is the libraries and the fuzz targets only
  add_subdirectory(app)
endif()

if(MESHLIT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(CTest)
if(BUILD_TESTING AND NOT MESHLIT_FUZZ)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
