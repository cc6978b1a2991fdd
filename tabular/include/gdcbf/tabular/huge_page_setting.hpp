// Whether gdcbf asks the kernel for transparent huge pages behind its large arrays (a model's, a
// solve's, a file's text): GDCBF_HUGE_PAGES=on (the default) or off, read once per process.
//
// Huge pages make first touches of fresh memory cheap where the kernel has free 2 MiB blocks at
// hand, as on bare metal and on virtual machines that keep their memory. A virtual machine whose
// balloon reports free memory to its host (virtio free page reporting, as Firecracker's) hands out
// exactly those blocks from memory the host has taken back: on the Intel machine of
// docs/performance.md, a process that starts a few seconds after the last one freed its memory pays
// 2-2.6 ms per MiB on huge pages against 0.4 ms on 4 KiB pages, and a one-off solve of the csma-like
// model takes 0.31-0.40 s with huge pages and 0.19-0.26 s with off. Run back to back, the same command
// is 1.1x faster with huge pages (the freed blocks are reused before the host takes them).
#pragma once

namespace gdcbf::tabular {

// Throws InputError naming GDCBF_HUGE_PAGES unless it is unset, "on" or "off"; for a program's start,
// where a misspelt setting gets an error line rather than a silent default.
void check_huge_page_setting();

// The setting this process runs with (an unknown text counts as on).
bool huge_pages_enabled();

}  // namespace gdcbf::tabular
