cmake_minimum_required(VERSION 3.10)
project(pdt)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)
option(PDT_WERROR "Treat compiler warnings as errors (the test command turns this on)" OFF)
if(PDT_WERROR)
  add_compile_options(-Werror)
endif()
# AddressSanitizer + UndefinedBehaviorSanitizer (scripts/sanitize.sh builds the gtests and
# the runner with it in a separate build tree); any report aborts the process.
option(PDT_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(PDT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  string(APPEND CMAKE_EXE_LINKER_FLAGS " -fsanitize=address,undefined")
  string(APPEND CMAKE_SHARED_LINKER_FLAGS " -fsanitize=address,undefined")
endif()

# libFuzzer targets (issue 12, scripts/fuzz.sh builds them with clang in .ws/build_fuzz):
# everything in that tree is instrumented for coverage, ASan and UBSan.
option(PDT_FUZZ "Build the libFuzzer targets of test/fuzz (needs clang)" OFF)
if(PDT_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  string(APPEND CMAKE_EXE_LINKER_FLAGS " -fsanitize=address,undefined")
  string(APPEND CMAKE_SHARED_LINKER_FLAGS " -fsanitize=address,undefined")
endif()

set(PDT_CATKIN_DEPS
  roscpp roslib nodelet pluginlib cv_bridge image_transport message_filters sensor_msgs nav_msgs
  geometry_msgs std_msgs visualization_msgs tf2 tf2_eigen tf2_ros tf2_geometry_msgs rosbag roslz4
  diagnostic_msgs diagnostic_updater)
find_package(catkin REQUIRED COMPONENTS ${PDT_CATKIN_DEPS} message_generation)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs objdetect)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
find_package(pybind11 CONFIG REQUIRED)
catkin_python_setup()
include_directories(SYSTEM ${OpenCV_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})

add_message_files(FILES
  DepthBlob.msg
  DepthBlobArray.msg
  DetectedPerson.msg
  DetectedPersonArray.msg
  TrackedPerson.msg
  TrackedPersonArray.msg
  MBOTpersonGTData.msg
  PersonGroundTruth.msg
  PersonGroundTruthArray.msg
)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES pdt_core pdt_config pdt_ros pdt_nodelets
  CATKIN_DEPENDS ${PDT_CATKIN_DEPS} message_runtime
  DEPENDS OpenCV EIGEN3 YAML_CPP
)

# ROS-free core: OpenCV, Eigen and std only. It gets no catkin include path, so a ROS
# header in src/core or include/pdt/core cannot compile, and it links no catkin library.
file(GLOB PDT_CORE_SOURCES CONFIGURE_DEPENDS src/core/*.cpp)
add_library(pdt_core ${PDT_CORE_SOURCES})
target_include_directories(pdt_core PUBLIC include)
target_link_libraries(pdt_core ${OpenCV_LIBS})

# The stages' parameters from config/*.yaml (include/pdt/config): ROS-free, so the runner,
# the tests and the Python module read the same keys as the nodelets without roscpp.
file(GLOB PDT_CONFIG_SOURCES CONFIGURE_DEPENDS src/config/*.cpp)
add_library(pdt_config ${PDT_CONFIG_SOURCES})
target_include_directories(pdt_config PUBLIC include)
target_link_libraries(pdt_config pdt_core ${YAML_CPP_LIBRARIES})

# Thin ROS glue: one nodelet per file in src/nodelets, registered in nodelet_plugins.xml.
# The ROS layer both the nodelets and the offline runner use (include/pdt/ros): message
# conversions, parameter loading, camera context, tracking session, markers.
file(GLOB PDT_ROS_SOURCES CONFIGURE_DEPENDS src/ros/*.cpp)
add_library(pdt_ros ${PDT_ROS_SOURCES})
target_include_directories(pdt_ros SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(pdt_ros pdt_config pdt_core ${catkin_LIBRARIES})
add_dependencies(pdt_ros ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})

# The nodelet plugins only (nodelet_plugins.xml); nothing else links them.
file(GLOB PDT_NODELET_SOURCES CONFIGURE_DEPENDS src/nodelets/*.cpp)
add_library(pdt_nodelets ${PDT_NODELET_SOURCES})
target_include_directories(pdt_nodelets SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(pdt_nodelets pdt_ros pdt_core ${catkin_LIBRARIES})
add_dependencies(pdt_nodelets ${PROJECT_NAME}_generate_messages_cpp ${catkin_EXPORTED_TARGETS})

# Benchmarks: one executable per src/bench/*.cpp, on the core library; they measure and
# print (speed targets live here, never in unit tests).
file(GLOB PDT_BENCH_SOURCES CONFIGURE_DEPENDS src/bench/*.cpp)
set(PDT_BENCH_TARGETS)
foreach(bench_source ${PDT_BENCH_SOURCES})
  get_filename_component(bench_name ${bench_source} NAME_WE)
  add_executable(pdt_${bench_name} ${bench_source})
  target_link_libraries(pdt_${bench_name} pdt_core ${OpenCV_LIBS})
  target_compile_definitions(pdt_${bench_name} PRIVATE PDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  list(APPEND PDT_BENCH_TARGETS pdt_${bench_name})
endforeach()

# The peers benchmark (scripts/bench_peers.py): pdt beside PCL's people detector and
# OpenCV's full-frame HOG and Haar on the same frames.
find_package(PCL REQUIRED COMPONENTS common io people segmentation sample_consensus filters)
add_executable(pdt_bench_peers src/bench_peers/bench_peers.cpp)
target_include_directories(pdt_bench_peers SYSTEM PRIVATE ${catkin_INCLUDE_DIRS}
  ${PCL_INCLUDE_DIRS})
target_link_libraries(pdt_bench_peers pdt_ros pdt_core ${PCL_LIBRARIES} ${OpenCV_LIBS})
target_compile_definitions(pdt_bench_peers PRIVATE PDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(pdt_bench_peers ${PROJECT_NAME}_generate_messages_cpp)
list(APPEND PDT_BENCH_TARGETS pdt_bench_peers)

# src/tools/bag_file_check.cpp decompresses chunks itself (lz4 through roslz4, bz2) to
# check a bag's records before rosbag parses them.
find_package(BZip2 REQUIRED)
set(PDT_BAG_CHECK_LIBRARIES ${BZIP2_LIBRARIES})
# The runner's bag input, also built into its gtests and its fuzz target.
set(PDT_BAG_INPUT_SOURCES src/tools/bag_input.cpp src/tools/bag_file_check.cpp
  src/tools/bag_message_bounds.cpp)

# Offline runner: the core pipeline over a bag, synchronously, no master.
add_executable(pdt_offline src/tools/offline_runner.cpp ${PDT_BAG_INPUT_SOURCES}
  src/tools/pipeline.cpp src/tools/progress.cpp src/tools/run_output.cpp)
target_include_directories(pdt_offline SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(pdt_offline pdt_ros pdt_core ${catkin_LIBRARIES} ${PDT_BAG_CHECK_LIBRARIES})
add_dependencies(pdt_offline ${PROJECT_NAME}_generate_messages_cpp)
target_compile_definitions(pdt_offline PRIVATE PDT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

# Python module `pdt` (python/pdt, issue 13): its compiled part pdt._core next to the
# generated pdt.msg, on the core and the config loader only (no ROS at import or run time).
# (add_library + pybind11_extension rather than pybind11_add_module, which catkin_lint
# cannot see through.)
add_library(pdt_python_core MODULE src/python/module.cpp src/python/arrays.cpp
  src/python/detector.cpp src/python/tracker.cpp src/python/types.cpp)
pybind11_extension(pdt_python_core)
set_target_properties(pdt_python_core PROPERTIES OUTPUT_NAME _core CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION})
target_link_libraries(pdt_python_core PRIVATE pybind11::module pdt_config pdt_core
  ${OpenCV_LIBS})
target_compile_definitions(pdt_python_core PRIVATE PDT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
install(TARGETS pdt_python_core LIBRARY DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION})

install(TARGETS pdt_core pdt_config pdt_ros pdt_nodelets pdt_offline ${PDT_BENCH_TARGETS}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/pdt/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY config launch models DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# Python tools: launchers next to the packages they import (each adds its own folder to
# sys.path), so they run from the install space as from the source tree.
catkin_install_python(PROGRAMS
  scripts/bench_generate.py
  scripts/bench_idle_gap.py
  scripts/bench_live_latency.py
  scripts/bench_memory.py
  scripts/bench_peers.py
  scripts/bench_python_binding.py
  scripts/bench_scaling.py
  scripts/soak.py
  scripts/bench_render.py
  scripts/pdt_contact_sheet
  scripts/pdt_evaluate
  scripts/pdt_generate
  scripts/pdt_import_real
  scripts/train_hog_svm.py
  scripts/tune_hog_threshold.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY scripts/pdt_bench scripts/pdt_eval scripts/pdt_faults scripts/pdt_hog scripts/pdt_real
  scripts/pdt_synth
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
  PATTERN __pycache__ EXCLUDE)

if(PDT_FUZZ)
  foreach(fuzz_name depth_segmentation detector tracker bag_input)
    set(fuzz_sources test/fuzz/fuzz_${fuzz_name}.cpp)
    if(fuzz_name STREQUAL "bag_input")
      list(APPEND fuzz_sources ${PDT_BAG_INPUT_SOURCES})
    endif()
    add_executable(pdt_fuzz_${fuzz_name} ${fuzz_sources})
    target_include_directories(pdt_fuzz_${fuzz_name} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
    target_link_libraries(pdt_fuzz_${fuzz_name} pdt_ros pdt_config pdt_core ${catkin_LIBRARIES}
      ${PDT_BAG_CHECK_LIBRARIES})
    add_dependencies(pdt_fuzz_${fuzz_name} ${PROJECT_NAME}_generate_messages_cpp)
    set_target_properties(pdt_fuzz_${fuzz_name} PROPERTIES LINK_FLAGS "-fsanitize=fuzzer")
    target_compile_definitions(pdt_fuzz_${fuzz_name} PRIVATE
      PDT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
    install(TARGETS pdt_fuzz_${fuzz_name} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  endforeach()
endif()

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # PCL only to read the real Kinect PCD frames in tests (binary_compressed, LZF).
  # Tier 1: one gtest binary per test/gtest/test_*.cpp, on the core library, no master.
  file(GLOB PDT_GTESTS CONFIGURE_DEPENDS test/gtest/test_*.cpp)
  list(FILTER PDT_GTESTS EXCLUDE REGEX
    "/test_(bag_input|ros_|person_detector|segmentation_real|tracking_session)[^/]*\\.cpp$")
  foreach(test_source ${PDT_GTESTS})
    get_filename_component(test_name ${test_source} NAME_WE)
    catkin_add_gtest(pdt_${test_name} ${test_source})
    target_include_directories(pdt_${test_name} SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    target_link_libraries(pdt_${test_name} pdt_config pdt_core ${PCL_LIBRARIES} gtest_main)
    target_compile_definitions(pdt_${test_name} PRIVATE
      PDT_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  endforeach()
  # Tier 1 on the ROS glue, still without a master: the nodelets' message and image
  # conversions (test_ros_conversions*.cpp), the offline runner's bag input helpers
  # (test_bag_input*.cpp, compiled with src/tools/bag_input.cpp), and the real-frame tests
  # that load the shipped config/*.yaml through the nodelets' parameter loading, and the
  # tracker nodelet's TrackingSession (test_tracking_session*.cpp: the estimate's target).
  file(GLOB PDT_GLUE_GTESTS CONFIGURE_DEPENDS test/gtest/test_ros_*.cpp
    test/gtest/test_bag_input*.cpp test/gtest/test_person_detector*.cpp
    test/gtest/test_segmentation_real*.cpp test/gtest/test_tracking_session*.cpp)
  foreach(test_source ${PDT_GLUE_GTESTS})
    get_filename_component(test_name ${test_source} NAME_WE)
    set(extra_sources)
    if(test_name MATCHES "^test_bag_input")
      set(extra_sources ${PDT_BAG_INPUT_SOURCES})
    endif()
    catkin_add_gtest(pdt_${test_name} ${test_source} ${extra_sources})
    target_include_directories(pdt_${test_name} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS}
      ${PCL_INCLUDE_DIRS})
    target_link_libraries(pdt_${test_name} pdt_ros pdt_core ${catkin_LIBRARIES}
      ${PCL_LIBRARIES} ${PDT_BAG_CHECK_LIBRARIES} gtest_main)
    add_dependencies(pdt_${test_name} ${PROJECT_NAME}_generate_messages_cpp)
    target_compile_definitions(pdt_${test_name} PRIVATE
      PDT_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  endforeach()
  # Tier 3: rostests that start a nodelet manager from a launch file and play a bag.
  file(GLOB PDT_ROSTESTS CONFIGURE_DEPENDS test/rostest/*.test)
  foreach(rostest_file ${PDT_ROSTESTS})
    add_rostest(${rostest_file})
  endforeach()
endif()
