add_executable(dem dem_main.cpp)
target_link_libraries(dem PRIVATE janssen_dem CLI11::CLI11)
