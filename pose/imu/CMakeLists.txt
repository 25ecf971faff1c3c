# Virtual IMUs: the device model (locations, the 24 combinations), IMU synthesis on the body mesh,
# consumer-device noise, training shards.
imuposer_part(imu
  src/device_model.cpp
  src/imu_synthesis.cpp
  src/device_noise.cpp
  src/training_data.cpp
)
target_link_libraries(imuposer_imu PUBLIC imuposer::motion)
