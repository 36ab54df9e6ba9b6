# coupler tests (see ../CMakeLists.txt for the helpers)
