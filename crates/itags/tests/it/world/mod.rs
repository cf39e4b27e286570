//! Maps: the RoboCup Rescue GML reader, ROS map_server grids, problems on the RoboCup test map.

mod gml_problem;
mod robocup;
mod ros;
