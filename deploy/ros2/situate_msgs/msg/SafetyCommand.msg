# The emergency stop (topic safety: reliable, transient local, keep last 1).
bool emergency_stop             # true: engaged
string source                   # who: "situate-server", an operator's name
string reason
