#pragma once
// The heap in transparent huge pages (2 MB), through glibc's own switch.
//
// Why: a worker serves hundreds of streams in turn, one device period each. A stream's state
// (pipeline, ring, queues) is spread over hundreds of 4 kB pages, so by the time the stream comes
// round again its pages have left the TLB and every block starts with page walks. In 2 MB pages
// the same state takes a few TLB entries. Measured side by side at 300 real-time streams on 2
// workers: worker CPU per stream-second 1.80/1.78/1.68 ms in 4 kB pages, 1.57/1.52/1.44 ms in
// huge pages (docs/bench.md).
//
// How: the kernel's usual THP mode ("madvise") backs memory with huge pages only where a
// program asks, and glibc asks for its heap when the tunable glibc.malloc.hugetlb=1 is set.
// Tunables are read once, when the process starts, so a program that wants them for itself
// sets the variable and executes itself again. The cost: resident memory grows to whole huge
// pages (partly used ones are wholly resident).
//
// Threads: the main thread, before any other thread exists.
#include <cstddef>  // defines __GLIBC__ (through <features.h>) before the test below

namespace jali::rt {

// glibc's malloc takes the tunable; a sanitizer build's allocator (ASan, TSan) does not.
#if defined(__linux__) && defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
inline constexpr bool kHugePageHeapSupported = true;
#else
inline constexpr bool kHugePageHeapSupported = false;
#endif

// True if kHugePageHeapSupported and this process's glibc heap was asked for huge pages
// (GLIBC_TUNABLES holds glibc.malloc.hugetlb=1 or =2).
bool heap_uses_huge_pages();

// If kHugePageHeapSupported, and unless GLIBC_TUNABLES already says something about
// glibc.malloc.hugetlb (the user's choice, e.g. =0 to opt out): adds glibc.malloc.hugetlb=1 to
// it and executes this program (its path from /proc/self/exe) again with the same arguments.
// Returns only if nothing was done or the exec failed (the process then runs on in 4 kB pages).
void reexec_with_huge_page_heap(char** argv);

}  // namespace jali::rt
