# One short main per program; the commands themselves live in the libraries.
function(radar_add_program name)
  add_executable(${name} ${ARGN})
  target_compile_definitions(${name} PRIVATE OMNI_VERSION="${PROJECT_VERSION}")
  target_link_libraries(${name} PRIVATE CLI11::CLI11 spdlog::spdlog)  # program.hpp
  radar_set_target_options(${name})
endfunction()

# octo_server --config FILE [--source URI] [--out PREFIX] ...: maps offline or live (--http).
radar_add_program(octo_server octo_server.cpp offline_command.cpp live_command.cpp ros_command.cpp)
target_link_libraries(octo_server PRIVATE octo_live octo_run octo_figures octo_ros)

# radar_plot PREFIX: redraws the run figures from PREFIX_figdata.cbor (written by --figures).
radar_add_program(radar_plot radar_plot.cpp)
target_link_libraries(radar_plot PRIVATE octo_figures)

# radar_emulator --source URI --listen HOST:PORT [--speed X]: streams a source as a radar link.
radar_add_program(radar_emulator radar_emulator.cpp)
target_link_libraries(radar_emulator PRIVATE octo_run radar_link)

# radar_calibrate: the radar's lever arm and range scale from a turn past one reflector.
radar_add_program(radar_calibrate radar_calibrate.cpp)
target_link_libraries(radar_calibrate PRIVATE octo_run doppler)
