# octo_server: the OctoMap/PCL edge and the programs, one library per folder:
#   map <- export <- eval;  pipeline (doppler, cone_projection, map);  config (every module's
#   options, and what the pipeline takes of them);  run (sources from the configuration, the offline run, the report);  figures;
#   viewer (the browser viewer, embedded at build time; PREFIX.html);  live (the --http server);  ros (the ROS 1 node,
#   --source ros; the only roscpp user);  apps (one short main per program).
add_subdirectory(map)
add_subdirectory(export)
add_subdirectory(eval)
add_subdirectory(viewer)
add_subdirectory(pipeline)
add_subdirectory(config)
add_subdirectory(run)
add_subdirectory(figures)
add_subdirectory(live)
add_subdirectory(ros)
add_subdirectory(apps)
