# HDF5 access shared by the engine and the fitter (neither links the other).
add_library(janssen_h5 STATIC h5file.cpp durable_rename.cpp)
target_include_directories(janssen_h5 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(janssen_h5 PUBLIC ${HDF5_C_LIBRARIES})
target_compile_definitions(janssen_h5 PUBLIC ${HDF5_DEFINITIONS})
