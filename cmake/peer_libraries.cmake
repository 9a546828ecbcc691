# Peer libraries that nobody here wrote, each optional: Debian's libmujoco-dev (MuJoCo 2.2) and
# liborocos-kdl-dev (Orocos KDL 1.5). scripts/setup-debian.sh installs both. The tests check
# the model against both and the plant against MuJoCo (tests/core/model/peer_dynamics_test.cpp,
# tests/core/sim/peer_plant_test.cpp), and the benchmarks time both users' law (and MuJoCo's
# plant) beside ours; where one is absent, its tests report as skipped and its rows are left out.
# Defines the interface targets passivearm_peer_mujoco and passivearm_peer_kdl (each adding
# PASSIVEARM_WITH_MUJOCO or PASSIVEARM_WITH_KDL) for those found; -DPASSIVEARM_PEERS=OFF looks
# for neither.
option(PASSIVEARM_PEERS "Look for the peer libraries (MuJoCo, KDL) of the tests and benchmarks" ON)
if(NOT PASSIVEARM_PEERS)
  message(STATUS "passivearm: peers off (PASSIVEARM_PEERS): their tests skip, their rows are out")
  return()
endif()

# The cache keeps a found path after the package is removed: look again when it is gone.
if(MUJOCO_INCLUDE_DIR AND NOT EXISTS "${MUJOCO_INCLUDE_DIR}/mujoco/mujoco.h")
  unset(MUJOCO_INCLUDE_DIR CACHE)
endif()
if(MUJOCO_LIBRARY AND NOT EXISTS "${MUJOCO_LIBRARY}")
  unset(MUJOCO_LIBRARY CACHE)
endif()
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
  message(STATUS "passivearm: peer MuJoCo found (${MUJOCO_LIBRARY})")
  add_library(passivearm_peer_mujoco INTERFACE)
  target_include_directories(passivearm_peer_mujoco SYSTEM INTERFACE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(passivearm_peer_mujoco INTERFACE ${MUJOCO_LIBRARY})
  target_compile_definitions(passivearm_peer_mujoco INTERFACE PASSIVEARM_WITH_MUJOCO)
else()
  message(STATUS "passivearm: peer MuJoCo not found (libmujoco-dev)")
endif()

find_package(orocos_kdl CONFIG QUIET)
find_library(PASSIVEARM_KDL_LIBRARY NAMES ${orocos_kdl_LIBRARIES} orocos-kdl)
find_path(PASSIVEARM_KDL_INCLUDE_DIR kdl/chain.hpp)
if(PASSIVEARM_KDL_LIBRARY AND PASSIVEARM_KDL_INCLUDE_DIR
   AND EXISTS "${PASSIVEARM_KDL_INCLUDE_DIR}/kdl/chain.hpp" AND EXISTS "${PASSIVEARM_KDL_LIBRARY}")
  message(STATUS "passivearm: peer Orocos KDL found (${PASSIVEARM_KDL_LIBRARY})")
  add_library(passivearm_peer_kdl INTERFACE)
  target_include_directories(passivearm_peer_kdl SYSTEM INTERFACE ${PASSIVEARM_KDL_INCLUDE_DIR})
  target_link_libraries(passivearm_peer_kdl INTERFACE ${PASSIVEARM_KDL_LIBRARY} Eigen3::Eigen)
  target_compile_definitions(passivearm_peer_kdl INTERFACE PASSIVEARM_WITH_KDL)
else()
  unset(PASSIVEARM_KDL_LIBRARY CACHE)
  unset(PASSIVEARM_KDL_INCLUDE_DIR CACHE)
  message(STATUS "passivearm: peer Orocos KDL not found (liborocos-kdl-dev)")
endif()
