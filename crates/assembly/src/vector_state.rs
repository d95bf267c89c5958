//! The vector unit's state after faer, cleared for the scalar code that
//! follows.
//!
//! faer's kernels (dispatched at run time to AVX2 or AVX-512) can return
//! with the upper halves of the vector registers dirty; every legacy-SSE
//! instruction after that — which is all of Rust's scalar f64 arithmetic
//! and float formatting in a build for baseline x86-64 — then pays a
//! false-dependency penalty. Measured on this project's machines,
//! formatting floats after one faer product ran 8 times slower (171
//! against 21 ns a value). `vzeroupper` ends the penalty; it is what the
//! compiler emits on leaving its own AVX code, and what faer's leaves out.

/// Marks the upper halves of the vector registers clean (`vzeroupper`)
/// where the CPU has AVX; nothing elsewhere. Called after faer's work and
/// before long runs of scalar code: a regime's basis, a block of sampled
/// rows.
#[inline]
pub fn clear_upper_vector_state() {
    #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
    if let Some(avx) = pulp::core_arch::x86::Avx::try_new() {
        avx._mm256_zeroupper();
    }
}
