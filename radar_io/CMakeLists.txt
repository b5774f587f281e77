# radar_io: the radar's data, one library per subsystem. Dependencies point one way:
#   core <- config (the YAML key engine), signal, pose <- link, usb, bag.
# The algorithm stages (doppler, cone_projection) link only radar_core.
add_subdirectory(core)
add_subdirectory(config)
add_subdirectory(signal)
add_subdirectory(pose)
add_subdirectory(link)
add_subdirectory(usb)
add_subdirectory(bag)
