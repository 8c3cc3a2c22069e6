// Counts every heap allocation of the process (malloc is interposed), for the no-allocation
// tests. Not available under AddressSanitizer, which owns malloc.
#pragma once

namespace walkex::test {

/// False under AddressSanitizer: counts are then always 0.
bool countingAllocations();
long allocationCount();

}  // namespace walkex::test
