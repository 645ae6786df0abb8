# Why a command did not do what it was asked (Situate's FailureKind on the wire). Any other
# failure is OTHER, with the name of the kind the domain declares in the result's `kind`.
uint8 OK=0
uint8 NOT_FOUND=1
uint8 NOT_GRASPED=2
uint8 NAVIGATION_FAILED=3
uint8 NOTHING_SEEN=4
uint8 OTHER=5
uint8 STOPPED=6
uint8 value
