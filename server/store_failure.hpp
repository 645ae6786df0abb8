#pragma once
// A request the store could not serve: 503 to the client, and a line in the server's log (the
// same message at most every 10 s, so a full disk under load does not flood the journal).
// Any thread.
#include "inference/result.hpp"
#include "server/facade.hpp"

namespace situate::server {

Outcome store_failure(const Error& e);

}  // namespace situate::server
