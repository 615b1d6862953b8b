// How the process keeps memory between frames.
#include "core/Memory.h"

#include <cstdlib> // defines __GLIBC__ where the C library is glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif
#if defined(__unix__)
#include <sys/resource.h>
#endif

namespace rf {

void keepFreedMemory() {
#if defined(__GLIBC__)
    mallopt(M_MMAP_MAX, 0);             // every block from the heap, none mapped on its own
    mallopt(M_TRIM_THRESHOLD, 1 << 30); // the heap top is not given back below 1 GiB...
    mallopt(M_TOP_PAD, 64 << 20);       // ...and grows in steps of 64 MiB
#endif
}

double peakResidentBytes() {
#if defined(__unix__)
    rusage usage{};
    if (getrusage(RUSAGE_SELF, &usage) == 0)
        return double(usage.ru_maxrss) * 1024.0; // kilobytes on Linux
#endif
    return 0.0;
}

} // namespace rf
