# nprt_curvature_study — the curvature study behind `nprt curvature-bench` and the curvature
# benchmark: its rows, files, tables and the estimators' montage (written as image files).
add_library(nprt_curvature_study STATIC src/curvature_study.cpp src/montage.cpp)
target_include_directories(nprt_curvature_study PUBLIC include)
target_link_libraries(nprt_curvature_study PUBLIC nprt_surfaces nprt::raster
                                           PRIVATE nprt_options nlohmann_json::nlohmann_json nprt_image_io)
