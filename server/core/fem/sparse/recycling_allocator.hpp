#pragma once
// SuiteSparse's allocator, replaced by one that recycles blocks per thread.
//
// CHOLMOD's supernodal numeric factorisation allocates and frees the same workspace blocks on
// every call (10 per factorisation of the paper's matrix). Freed blocks are kept in a small
// per-thread list and handed back for a request of the same size, so from the second
// factorisation on a refactor in the step loop touches the system heap not at all.

namespace myofem {

/// Points SuiteSparse_config's malloc/calloc/realloc/free at the recycling allocator. Call
/// before any CHOLMOD object exists (CholmodFactor does); idempotent.
void install_recycling_allocator();

}  // namespace myofem
