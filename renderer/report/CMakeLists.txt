# Reports: sequences × combinations predicted by the model, then videos, figures and index.html.
imuposer_part(report src/report.cpp src/report_method.cpp src/method_sources.cpp src/regression_images.cpp)
target_link_libraries(imuposer_report PUBLIC imuposer::figures imuposer::model)
