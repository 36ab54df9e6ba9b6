# The intruder: a stranger's program made from msgs/coflux.idl alone (idlc's types and Cyclone's C
# API, no coflux library), for the security and fault tests (tests/coupler/faults_test.cpp).
add_executable(intruder intruder.cpp)
target_link_libraries(intruder PRIVATE coflux_wire_idl CycloneDDS::ddsc CLI11::CLI11)
