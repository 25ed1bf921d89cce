cmake_minimum_required(VERSION 3.18...3.31)
project(shockheat LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Python 3.10 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
find_package(SUNDIALS CONFIG REQUIRED COMPONENTS cvodes nvecserial sunmatrixdense sunlinsoldense)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# ---- built-in models: generated C code compiled into the extension -----------------------------
# The generator runs by file path with the build's Python at configure time (CMake must know the
# generated file names) and again when the model package changes. Output layout: cpp/README.md.
set(SHOCKHEAT_MODEL_GENERATOR "${CMAKE_CURRENT_SOURCE_DIR}/python/shockheat/codegen/generate_builtin.py"
    CACHE FILEPATH "Python script writing the built-in models (run as: python SCRIPT --out DIR)")
set(_gen_dir "${CMAKE_CURRENT_BINARY_DIR}/generated")
file(REMOVE_RECURSE "${_gen_dir}")
# Runs a generator script by path with the source tree's package on PYTHONPATH.
function(shockheat_generate what script)
  execute_process(
    COMMAND ${CMAKE_COMMAND} -E env "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}/python"
            "${Python_EXECUTABLE}" "${script}" --out "${_gen_dir}"
    RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "${what} generator ${script} failed (${_rc})")
  endif()
endfunction()
shockheat_generate("model" "${SHOCKHEAT_MODEL_GENERATOR}")
include("${_gen_dir}/sources.cmake")  # sets SHOCKHEAT_BUILTIN_SOURCES (names relative to the dir)
list(TRANSFORM SHOCKHEAT_BUILTIN_SOURCES PREPEND "${_gen_dir}/")

# ---- built-in design kernels (python/shockheat/optimize/design_kernel.py): one per built-in model
set(SHOCKHEAT_KERNEL_GENERATOR "${CMAKE_CURRENT_SOURCE_DIR}/python/shockheat/optimize/generate_builtin_kernels.py"
    CACHE FILEPATH "Python script writing the built-in design kernels (run as: python SCRIPT --out DIR)")
shockheat_generate("design kernel" "${SHOCKHEAT_KERNEL_GENERATOR}")
include("${_gen_dir}/kernel_sources.cmake")  # sets SHOCKHEAT_KERNEL_SOURCES
list(TRANSFORM SHOCKHEAT_KERNEL_SOURCES PREPEND "${_gen_dir}/")
# -O1: measured on the 10.24 s standard design (5120 RK4 steps), a second-order rollout takes
# 9.6 ms at -O1, 9.3 ms at -O2 and 10.9 ms at -Og, for 5.1 s, 8.9 s and 3.6 s of compile time.
set_source_files_properties(${SHOCKHEAT_KERNEL_SOURCES} PROPERTIES COMPILE_OPTIONS "-O1")
file(GLOB_RECURSE _model_py CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/python/shockheat/*.py")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${SHOCKHEAT_MODEL_GENERATOR}"
             "${SHOCKHEAT_KERNEL_GENERATOR}" ${_model_py})

# ---- the extension ---------------------------------------------------------------------------
python_add_library(_core MODULE WITH_SOABI
  cpp/bindings/design.cpp
  cpp/bindings/module.cpp
  cpp/bindings/tables.cpp
  cpp/src/batch.cpp
  cpp/src/cvodes_callbacks.cpp
  cpp/src/cvodes_integrator.cpp
  cpp/src/design_kernel.cpp
  cpp/src/generated_function.cpp
  cpp/src/harmonic_road.cpp
  cpp/src/json_lite.cpp
  cpp/src/model.cpp
  cpp/src/number_rows.cpp
  cpp/src/rk4_integrator.cpp
  cpp/src/rk4_sensitivities.cpp
  cpp/src/road_table.cpp
  cpp/src/simulation.cpp
  cpp/src/small_vector.cpp
  "${_gen_dir}/builtin_models.cpp" ${SHOCKHEAT_BUILTIN_SOURCES}
  "${_gen_dir}/builtin_kernels.cpp" ${SHOCKHEAT_KERNEL_SOURCES})
target_include_directories(_core PRIVATE cpp/include "${_gen_dir}")
# Generated C: keep its symbols out of the module's dynamic symbol table (no clash with a
# run-time library of the same model) and build it as CasADi expects (no fast-math).
set_target_properties(_core PROPERTIES C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden
                                       VISIBILITY_INLINES_HIDDEN ON)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(_core PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra>)
endif()

# Static SUNDIALS: no run-time library lookup. Debian's archives are position-independent (no
# R_X86_64_32 relocations), so they link into the shared module; set SHOCKHEAT_SUNDIALS_SHARED=ON
# where they are not.
option(SHOCKHEAT_SUNDIALS_SHARED "Link the shared SUNDIALS libraries instead of the static ones" OFF)
if(SHOCKHEAT_SUNDIALS_SHARED)
  set(_sun_kind shared)
else()
  set(_sun_kind static)
endif()
target_link_libraries(_core PRIVATE
  pybind11::headers
  SUNDIALS::cvodes_${_sun_kind} SUNDIALS::nvecserial_${_sun_kind}
  SUNDIALS::sunmatrixdense_${_sun_kind} SUNDIALS::sunlinsoldense_${_sun_kind}
  Eigen3::Eigen ${CMAKE_DL_LIBS})
find_package(Threads REQUIRED)
target_link_libraries(_core PRIVATE Threads::Threads)

install(TARGETS _core LIBRARY DESTINATION shockheat)
