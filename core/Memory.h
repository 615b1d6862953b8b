// How the process keeps memory between frames.
#pragma once

namespace rf {

/// @brief Makes freed memory stay in the process for the next allocation instead of going back
/// to the operating system (glibc: no mmap per large block, no trimming of the heap top).
/// A stage allocates its output arrays afresh every frame; when the last frame's arrays were
/// unmapped, every page of the new ones is faulted in again (on a 1M-triangle mesh that was a
/// quarter of the frame). Kept memory is reused at once. The process's resident size stays at
/// its peak, which is what a renderer run frame after frame holds anyway. Call once, at the
/// start of main, before threads start; elsewhere than glibc it does nothing.
void keepFreedMemory();

/// The process's peak resident set size so far, in bytes (getrusage's ru_maxrss; 0 where it is
/// not available). With keepFreedMemory that is also what it holds at the end.
double peakResidentBytes();

} // namespace rf
