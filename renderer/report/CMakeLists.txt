# Reports: sequences × combinations predicted by the model, then videos, figures and index.html.
imuposer_part(report src/report.cpp)
target_link_libraries(imuposer_report PUBLIC imuposer::figures imuposer::model)
