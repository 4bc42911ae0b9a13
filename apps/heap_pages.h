// Copyright 2026 The pvr authors.
// SPDX-License-Identifier: Apache-2.0
//
// The process heap, set up for frames. A frame allocates tens of megabytes (the image, the pixel
// mask and entry table, the load image and pixel maps of the remap, the replicas a rank receives),
// and every 4 KiB page touched for the first time costs a page fault (docs/mpi-pipeline.md counts
// them). So:
//  - freed memory stays in the heap (no trimming, no mmap for big blocks), and a later frame's
//    buffers reuse the pages an earlier one touched;
//  - the heap asks the kernel for transparent huge pages (madvise MADV_HUGEPAGE, which is what
//    /sys/kernel/mm/transparent_hugepage/enabled = madvise, the common default, waits for), so the
//    pages it does touch fault in 2 MiB at a time, 512 times fewer faults. Where the kernel has huge
//    pages off (or always on) the advice changes nothing.
// With glibc's allocator only (elsewhere configureHeap does nothing). PVR_PLAIN_HEAP=1 in the
// environment keeps freed memory but gives no huge-page advice, to measure what the advice buys.
#pragma once

namespace pvr_app {

// Call once, first thing in main: keeps freed memory, reserves heap address space ahead of use
// and advises huge pages on it.
void configureHeap();

// The heap may have grown past what configureHeap advised (a bigger mesh or image than its
// reserve): advise the new part too. Cheap (one sbrk(0)); call between frames.
void adviseHeapGrowth();

// The heap's extent in bytes: what glibc's arenas hold less the main arena's free block at its
// top (mallinfo2's arena - keepcost; -1 with another allocator), i.e. memory below the top, in
// use or free. It rises when a frame grows the heap into pages never touched before; it falls
// when a block next to the top is freed (the pages stay: the heap is not trimmed).
long long heapExtent();

}  // namespace pvr_app
