# The live system's per-tick core: device streams and tracking (live) → the online network and
# refinement (model) → a pose. No sockets: cli/live.cpp owns the network.
imuposer_part(live_pose
  src/live_poser.cpp
)
target_link_libraries(imuposer_live_pose PUBLIC imuposer::live imuposer::model)
