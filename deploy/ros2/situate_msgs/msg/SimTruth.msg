# A simulator's true world, for the operator (JSON texts; see schemas/robot.idl).
string robot
string contents_json
string facts_json
string handed_over_json
