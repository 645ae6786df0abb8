# situate-sim's run-time controls (a real robot ignores them); see schemas/robot.idl.
string verb
string arg
string arg2
string arg3
int32 times
