# Virtual IMUs: the device model (locations, the 24 combinations), IMU synthesis on the body mesh,
# consumer-device noise, training shards; recorded IMUs (IMU files, DIP-IMU, the IMUPoser dataset).
imuposer_part(imu
  src/device_model.cpp
  src/imu_synthesis.cpp
  src/device_noise.cpp
  src/placement.cpp
  src/tempo.cpp
  src/training_data.cpp
  src/imu_file.cpp
  src/dip_imu.cpp
  src/imuposer_dataset.cpp
  src/processed_dataset.cpp
)
target_link_libraries(imuposer_imu PUBLIC imuposer::motion)
