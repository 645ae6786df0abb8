# The robot's status, republished after every change (topic status: reliable, transient local,
# keep last 1).
string robot
string at                       # while moving: the place it came from until it arrives
ArmState[] arms
string state                    # "idle", "busy" (a move under way), "stopping"
uint64 busy_command_id          # the move under way (0 when idle)
string destination              # where the move under way goes ("" when idle)
string reactive                 # "", "emergency_stop", "obstacle": the reactive system acting
string reactive_detail
