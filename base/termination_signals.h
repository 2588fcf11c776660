#pragma once

namespace legd {

// SIGINT and SIGTERM are blocked in every thread and taken synchronously by
// one thread with sigwait, so shutdown runs as ordinary code (gRPC must never
// be called from a signal handler). Call Block before starting any thread, so
// that every thread inherits the mask.
void BlockTerminationSignals();

// Waits for SIGINT or SIGTERM and returns its number.
int WaitForTerminationSignal();

}  // namespace legd
