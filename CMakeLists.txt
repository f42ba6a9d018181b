cmake_minimum_required(VERSION 3.20)
project(ChuteLab VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(CHUTELAB_NATIVE "Tune for the build machine's CPU (-march=native); OFF: a portable build (x86-64 \
baseline, SSE2 packs and the scalar touch test) with its AVX-512 twin, as the .deb contains" ON)
option(CHUTELAB_AVX512_TWIN "Portable builds (CHUTELAB_NATIVE=OFF) on x86-64: build the program a second time for \
x86-64-v4 (AVX-512) and install it in libexec/chutelab; the installed portable binary starts it on a CPU that has \
AVX-512 (src/run/install_paths.hpp)" ON)
# Internal: the -march of the twin's own build (set by the portable build's ExternalProject below).
set(CHUTELAB_ISA "" CACHE STRING "Build for this -march only: the AVX-512 twin of a portable build (internal)")
option(CHUTELAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CHUTELAB_TESTS "Build the GoogleTest suite" ON)
option(CHUTELAB_MPI "Distribute sweeps with MPI when Open MPI is found" ON)
# Unity builds of the program's libraries (not of the tests): each layer compiles in batches of
# 8 files that parse their shared headers once; a fresh build of the program takes about a third
# of the CPU time (docs/demo.md, "Building for the demo"). OFF suits editing one file at a time
# (a batch recompiles as a whole).
option(CHUTELAB_UNITY "Unity builds of the program's libraries" ON)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# sqrt without the errno branch (nothing reads errno), so the contact loop can vectorise.
add_compile_options(-fno-math-errno)
if(CHUTELAB_ISA)
  add_compile_options(-march=${CHUTELAB_ISA} -mtune=generic)
  set(CHUTELAB_KERNELS ${CHUTELAB_ISA})
elseif(CHUTELAB_NATIVE AND NOT CHUTELAB_SANITIZE)
  add_compile_options(-march=native)
  set(CHUTELAB_KERNELS native)
else()
  set(CHUTELAB_KERNELS x86-64)
endif()
if(CHUTELAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
option(CHUTELAB_FUZZ "Build only the libFuzzer targets tests/fuzz/fuzz_*.cpp (clang; scripts/fuzz.sh)" OFF)
if(CHUTELAB_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(ZLIB REQUIRED)  # CRC-32 of checkpoint seals
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel IOXML RenderingCore RenderingOpenGL2 RenderingAnnotation
  RenderingContext2D RenderingContextOpenGL2 ChartsCore ViewsContext2D InteractionStyle
  FiltersSources FiltersCore IOImage RenderingFreeType IOInfovis)
# Off-screen OpenGL: a surfaceless Mesa EGL context (render/offscreen_gl.cpp).
find_package(OpenGL REQUIRED COMPONENTS EGL)
if(CHUTELAB_MPI)
  find_package(MPI COMPONENTS C)
endif()

# One library per layer (docs/architecture.md). A layer's headers reach only the layers above it:
# each library's include path is a folder holding links to its own source folder, and it sees
# the folders of the layers it links, nothing else. An #include that points up names a folder
# that is not on the path, and the build fails there.
#   chutelab_layer(NAME FOLDER [DEPS...]): library chutelab_NAME from src/FOLDER/*.cpp.
function(chutelab_unity target)
  if(CHUTELAB_UNITY)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
endfunction()
function(chutelab_layer name folder)
  set(root ${CMAKE_BINARY_DIR}/layers/${name})
  file(MAKE_DIRECTORY ${root})
  file(CREATE_LINK ${CMAKE_SOURCE_DIR}/src/${folder} ${root}/${folder} SYMBOLIC)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${folder}/*.cpp)
  list(REMOVE_ITEM sources ${CMAKE_SOURCE_DIR}/src/cli/main.cpp)
  if(sources)
    add_library(chutelab_${name} STATIC ${sources})
    chutelab_unity(chutelab_${name})
    target_include_directories(chutelab_${name} PUBLIC ${root})
    target_link_libraries(chutelab_${name} PUBLIC ${ARGN})
  else()
    add_library(chutelab_${name} INTERFACE)
    target_include_directories(chutelab_${name} INTERFACE ${root})
    target_link_libraries(chutelab_${name} INTERFACE ${ARGN})
  endif()
endfunction()

# What does not draw: the contact law's parts, the engine, the chute, measuring, files.
chutelab_layer(model model Eigen3::Eigen)
target_compile_definitions(chutelab_model INTERFACE CHUTELAB_VERSION="${PROJECT_VERSION}")
# The source tree's path goes into one file only (install_paths.cpp; tests/test_paths.cpp for the
# tests): every other object is then the same in every checkout, and ccache shares it.
# So do the kernels' instruction set and, in a portable build, where its AVX-512 twin is installed.
include(GNUInstallDirs)
set(CHUTELAB_TWIN_BUILD OFF)
if(NOT CHUTELAB_NATIVE AND CHUTELAB_AVX512_TWIN AND NOT CHUTELAB_ISA AND NOT CHUTELAB_SANITIZE AND NOT CHUTELAB_FUZZ
   AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(CHUTELAB_TWIN_BUILD ON)
  set(CHUTELAB_TWIN_DIR ${CMAKE_INSTALL_LIBEXECDIR}/chutelab)
  file(RELATIVE_PATH twin_from_bin ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBEXECDIR}/chutelab/chutelab-x86-64-v4)
endif()
set(install_paths_defs CHUTELAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}" CHUTELAB_KERNELS="${CHUTELAB_KERNELS}")
if(CHUTELAB_TWIN_BUILD)
  list(APPEND install_paths_defs CHUTELAB_TWIN="${twin_from_bin}")
endif()
set_source_files_properties(src/run/install_paths.cpp PROPERTIES COMPILE_DEFINITIONS "${install_paths_defs}")
chutelab_layer(engine engine chutelab_model OpenMP::OpenMP_CXX)
chutelab_layer(chute chute chutelab_engine)
chutelab_layer(measure measure chutelab_engine nlohmann_json::nlohmann_json)
chutelab_layer(io io chutelab_measure chutelab_chute tomlplusplus::tomlplusplus ${HDF5_C_LIBRARIES} ZLIB::ZLIB)
target_include_directories(chutelab_io PUBLIC ${HDF5_C_INCLUDE_DIRS})

# Fuzzing build: the layers below the drawing and one executable per target, nothing else.
if(CHUTELAB_FUZZ)
  file(GLOB FUZZ_SOURCES CONFIGURE_DEPENDS tests/fuzz/fuzz_*.cpp)
  foreach(src ${FUZZ_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE chutelab_io chutelab_chute)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
  # The scene fuzzer also checks the scene -> configuration step of the run layer.
  target_sources(fuzz_scene PRIVATE src/run/configure.cpp)
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/layers/run)
  file(CREATE_LINK ${CMAKE_SOURCE_DIR}/src/run ${CMAKE_BINARY_DIR}/layers/run/run SYMBOLIC)
  target_include_directories(fuzz_scene PRIVATE ${CMAKE_BINARY_DIR}/layers/run)
  add_executable(make_fuzz_corpus tests/fuzz/make_fuzz_corpus.cpp)
  target_link_libraries(make_fuzz_corpus PRIVATE chutelab_io chutelab_chute)
  return()
endif()

# What a user looks at: VTK files, off-screen images, plots, movies (headers included by name).
file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS render/*.cpp)
add_library(chutelab_render STATIC ${RENDER_SOURCES})
chutelab_unity(chutelab_render)
target_include_directories(chutelab_render PUBLIC render)
target_link_libraries(chutelab_render PUBLIC chutelab_io ${VTK_LIBRARIES} OpenGL::EGL)
vtk_module_autoinit(TARGETS chutelab_render MODULES ${VTK_LIBRARIES})

# The one Run; the studies (sweep, tradeoff), the classroom (demo, live, serve) and the bench on
# it; the commands on top, main.cpp alone in the executable.
chutelab_layer(run run chutelab_chute chutelab_io chutelab_render)
chutelab_layer(studies studies chutelab_run)
# Compiled alone: theta_stop_fit.cpp's pragma against GCC 12's false -Wmaybe-uninitialized in
# its own intrinsics (Eigen's LM inlined) covers only its own translation unit; lesson_server.cpp
# keeps per-client types in an anonymous namespace inside LessonServer::Impl, which GCC flags
# (-Wsubobject-linkage) once the file is included into a unity batch.
set_source_files_properties(src/studies/sweep/theta_stop_fit.cpp src/classroom/lesson_server.cpp
                            PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
if(MPI_C_FOUND)
  target_link_libraries(chutelab_studies PUBLIC MPI::MPI_C)
  target_compile_definitions(chutelab_studies PUBLIC CHUTELAB_HAVE_MPI=1)
endif()
# The classroom page (src/classroom/page/) compiled into the binary: `serve` works offline and
# never opens a file for a request.
file(GLOB PAGE_ASSETS CONFIGURE_DEPENDS src/classroom/page/*)
set(PAGE_ASSETS_CPP ${CMAKE_BINARY_DIR}/generated/page_assets.cpp)
string(REPLACE ";" "|" PAGE_ASSETS_ARG "${PAGE_ASSETS}")  # one shell word
add_custom_command(OUTPUT ${PAGE_ASSETS_CPP}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/generated
  COMMAND ${CMAKE_COMMAND} "-DOUT=${PAGE_ASSETS_CPP}" "-DASSETS=${PAGE_ASSETS_ARG}" -P ${CMAKE_SOURCE_DIR}/cmake/embed_assets.cmake
  DEPENDS ${PAGE_ASSETS} ${CMAKE_SOURCE_DIR}/cmake/embed_assets.cmake
  COMMENT "Embedding the classroom page" VERBATIM)
# HTTP for `serve`: Debian's cpp-httplib (a compiled library; its pkg-config flags set the
# features it was built with, which change its classes' layout).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
chutelab_layer(classroom classroom chutelab_run PkgConfig::HTTPLIB)
target_sources(chutelab_classroom PRIVATE ${PAGE_ASSETS_CPP})
chutelab_layer(bench bench chutelab_run)
chutelab_layer(cli cli chutelab_studies chutelab_classroom chutelab_bench CLI11::CLI11)
# The commands' files are mostly CLI11 (header-only in Debian 12; its templates are 5.5 of the
# 7.8 CPU s of a command's file even at -O0): its header is parsed once for the layer (a
# precompiled header), and the layer is compiled at -O1, since option parsing runs once per
# command. 115 -> 76 CPU s for the 15 files (docs/demo.md, "Building for the demo"). With
# ccache, set its sloppiness to pch_defines,time_macros or these files are never cached.
option(CHUTELAB_PCH "Precompile CLI11 for the command layer" ON)
if(CHUTELAB_PCH)
  target_precompile_headers(chutelab_cli PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <filesystem> <string> <vector>)
endif()
target_compile_options(chutelab_cli PRIVATE -O1)
add_executable(chutelab src/cli/main.cpp)
target_link_libraries(chutelab PRIVATE chutelab_cli)
# The off-screen GL shim resolves GLX entry points from the executable itself.
set_target_properties(chutelab PROPERTIES ENABLE_EXPORTS ON)

# The AVX-512 twin's own build: the program only.
if(CHUTELAB_ISA)
  return()
endif()

# ---- installing: cmake --install BUILD [--prefix P]; a .deb: cpack -G DEB (scripts/package.sh) ----
install(TARGETS chutelab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(CHUTELAB_TWIN_BUILD)
  # The same sources, configured again for x86-64-v4 (AVX-512: packs of 8, the packed touch test
  # and neighbour scan) in twin-x86-64-v4/. Separate executables, not a second copy of the
  # kernel objects in this one: the inline library code (Eigen, libstdc++) such objects hold
  # would be merged by the linker with this binary's, and AVX-512 instructions could reach the
  # portable path.
  include(ExternalProject)
  set(twin_launchers "")  # (ccache, where this build has it, from its cache or the environment)
  foreach(lang C CXX)
    if(CMAKE_${lang}_COMPILER_LAUNCHER)
      list(APPEND twin_launchers -DCMAKE_${lang}_COMPILER_LAUNCHER=${CMAKE_${lang}_COMPILER_LAUNCHER})
    elseif(DEFINED ENV{CMAKE_${lang}_COMPILER_LAUNCHER})
      list(APPEND twin_launchers -DCMAKE_${lang}_COMPILER_LAUNCHER=$ENV{CMAKE_${lang}_COMPILER_LAUNCHER})
    endif()
  endforeach()
  ExternalProject_Add(chutelab_twin
    SOURCE_DIR ${CMAKE_SOURCE_DIR}
    BINARY_DIR ${CMAKE_BINARY_DIR}/twin-x86-64-v4
    CMAKE_ARGS -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE} -DCHUTELAB_ISA=x86-64-v4 -DCHUTELAB_NATIVE=OFF
               -DCHUTELAB_TESTS=OFF -DCHUTELAB_MPI=${CHUTELAB_MPI}
               -DCMAKE_C_COMPILER=${CMAKE_C_COMPILER} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
               ${twin_launchers}
    BUILD_ALWAYS ON   # its sources are this tree's: its own make decides what is out of date
    INSTALL_COMMAND "")
  install(PROGRAMS ${CMAKE_BINARY_DIR}/twin-x86-64-v4/chutelab DESTINATION ${CHUTELAB_TWIN_DIR}
          RENAME chutelab-x86-64-v4)
endif()
install(DIRECTORY scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/chutelab/scenes)
install(DIRECTORY bench/ DESTINATION ${CMAKE_INSTALL_DATADIR}/chutelab/bench)
install(FILES scripts/reproduction_check.py DESTINATION ${CMAKE_INSTALL_DATADIR}/chutelab/scripts)
set(CHUTELAB_DOCDIR ${CMAKE_INSTALL_DATADIR}/doc/chutelab)  # GNUInstallDirs' DOCDIR would be doc/ChuteLab
install(FILES README.md DESTINATION ${CHUTELAB_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CHUTELAB_DOCDIR})
# The man page, from the command line's own help (chutelab man): it never disagrees with --help.
set(MAN_PAGE ${CMAKE_BINARY_DIR}/chutelab.1.gz)
add_custom_command(OUTPUT ${MAN_PAGE}
  COMMAND $<TARGET_FILE:chutelab> man > ${CMAKE_BINARY_DIR}/chutelab.1
  COMMAND gzip -9nf ${CMAKE_BINARY_DIR}/chutelab.1
  DEPENDS chutelab COMMENT "Writing the man page" VERBATIM)
add_custom_target(man_page ALL DEPENDS ${MAN_PAGE})
install(FILES ${MAN_PAGE} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
if(CHUTELAB_NATIVE)
  message(STATUS "CHUTELAB_NATIVE=ON: tuned for this CPU; a package for other machines needs -DCHUTELAB_NATIVE=OFF")
elseif(NOT CHUTELAB_TWIN_BUILD)
  message(STATUS "Portable build without the AVX-512 twin: the SSE2 packs and scalar touch test everywhere")
endif()
set(CPACK_PACKAGE_NAME chutelab)
set(CPACK_PACKAGE_CONTACT "ChuteLab developers <chutelab@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "DEM simulations of dense granular flows down a bumpy incline")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)   # the library packages the binary links, by dpkg-shlibdeps
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "ffmpeg, fonts-dejavu-core, libgl1-mesa-dri")  # movies, text, pictures
include(CPack)

if(CHUTELAB_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # tests/<layer>/test_<unit>.cpp, mirroring src/; the fixtures they share are in tests/.
  file(GLOB TEST_SOURCES CONFIGURE_DEPENDS tests/*/test_*.cpp)
  add_executable(chutelab_tests ${TEST_SOURCES} tests/test_paths.cpp)
  target_include_directories(chutelab_tests PRIVATE tests)
  target_link_libraries(chutelab_tests PRIVATE chutelab_cli GTest::gtest GTest::gtest_main)
  set_target_properties(chutelab_tests PROPERTIES ENABLE_EXPORTS ON)
  set_source_files_properties(tests/test_paths.cpp PROPERTIES COMPILE_DEFINITIONS
    "CHUTELAB_BINARY=\"$<TARGET_FILE:chutelab>\";CHUTELAB_SCENES=\"${CMAKE_SOURCE_DIR}/scenes\";CHUTELAB_SOURCE_DIR=\"${CMAKE_SOURCE_DIR}\"")
  add_dependencies(chutelab_tests chutelab)
  gtest_discover_tests(chutelab_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  # cmake --install into a temporary prefix, then the installed binary checks a shipped scene.
  add_test(NAME Install.IntoATemporaryPrefixAndCheckAShippedScene
           COMMAND bash ${CMAKE_SOURCE_DIR}/tests/install/test_install.sh ${CMAKE_BINARY_DIR} ${CMAKE_COMMAND})
  set_tests_properties(Install.IntoATemporaryPrefixAndCheckAShippedScene PROPERTIES TIMEOUT 300)
endif()
