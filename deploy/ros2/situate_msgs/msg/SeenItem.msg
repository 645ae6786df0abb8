# One package perception saw: three sodas are three of these.
string item
float64 confidence              # 0..1
geometry_msgs/Pose pose         # in the map frame
