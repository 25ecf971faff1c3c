# Live mode without the network: the IMUPoser apps' UDP messages (and the status message for device
# tracking), device tracking, calibration, and the 25 Hz clock. No sockets and no libtorch here.
imuposer_part(live
  src/packet.cpp
  src/device_tracker.cpp
  src/calibration.cpp
  src/device_stream.cpp
  src/tracking_study.cpp
  src/placement_classifier.cpp
)
# The phone placement model (the IMU-only fallback) is embedded when present (`imuposer live placement` writes it).
imuposer_embed_file(src/placement_classifier.cpp IMUPOSER_PLACEMENT_MODEL_PATH "${CMAKE_SOURCE_DIR}/assets/models/placement.json")
target_link_libraries(imuposer_live PUBLIC imuposer::imu)
