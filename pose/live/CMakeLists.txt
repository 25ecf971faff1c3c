# Live mode without the network: the IMUPoser apps' UDP messages (and the status message for device
# tracking), device tracking, calibration, and the 25 Hz clock. No sockets and no libtorch here.
imuposer_part(live
  src/packet.cpp
  src/device_tracker.cpp
  src/calibration.cpp
  src/device_stream.cpp
)
target_link_libraries(imuposer_live PUBLIC imuposer::imu)
