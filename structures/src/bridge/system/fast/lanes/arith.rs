//! The arithmetic of the lanes: every operation is one IEEE operation per lane, never
//! fused, so every implementation gives the same bits.
//!
//! The portable implementation is plain loops over the lanes. Left to itself, LLVM
//! vectorises the kernel's short loops over the state (modes, vehicle DOFs) instead of
//! over the lanes, and then needs gathers and scalar code for each lane (the profile
//! showed about 32 instructions for each 8-lane multiply–add of the y-block update). The
//! AVX implementation states the lanes as two 256-bit registers, which leaves LLVM
//! nothing to re-vectorise.

use super::{LANES, V};

/// Lane arithmetic: `a op b` in every lane. A value of an implementing type is a token
/// that its instructions exist on this CPU.
pub(super) trait Arith: Copy {
    fn add(self, a: V, b: V) -> V;
    fn sub(self, a: V, b: V) -> V;
    fn mul(self, a: V, b: V) -> V;
    fn div(self, a: V, b: V) -> V;
    fn sqrt(self, a: V) -> V;
    /// `−a` (the sign bit flipped, as Rust's `-x`).
    fn neg(self, a: V) -> V;
}

/// The target's baseline instructions, as the compiler vectorises the loops.
#[derive(Debug, Clone, Copy)]
pub(super) struct Portable;

impl Arith for Portable {
    #[inline(always)]
    fn add(self, a: V, b: V) -> V {
        V(std::array::from_fn(|l| a[l] + b[l]))
    }
    #[inline(always)]
    fn sub(self, a: V, b: V) -> V {
        V(std::array::from_fn(|l| a[l] - b[l]))
    }
    #[inline(always)]
    fn mul(self, a: V, b: V) -> V {
        V(std::array::from_fn(|l| a[l] * b[l]))
    }
    #[inline(always)]
    fn div(self, a: V, b: V) -> V {
        V(std::array::from_fn(|l| a[l] / b[l]))
    }
    #[inline(always)]
    fn sqrt(self, a: V) -> V {
        V(a.0.map(f64::sqrt))
    }
    #[inline(always)]
    fn neg(self, a: V) -> V {
        V(a.0.map(|x| -x))
    }
}

/// AVX: the 8 lanes as two 256-bit registers. Only [`Avx::detect`] makes one, so holding
/// one proves the CPU has AVX2.
#[cfg(target_arch = "x86_64")]
#[derive(Debug, Clone, Copy)]
pub(super) struct Avx(());

#[cfg(target_arch = "x86_64")]
impl Avx {
    /// The token, if this CPU has AVX2.
    pub(super) fn detect() -> Option<Self> {
        std::arch::is_x86_feature_detected!("avx2").then_some(Self(()))
    }
}

#[cfg(target_arch = "x86_64")]
mod avx {
    use super::{LANES, V};
    pub(super) use std::arch::x86_64::__m256d as R;
    use std::arch::x86_64::{_mm256_load_pd, _mm256_store_pd};

    const _: () = assert!(LANES == 8);

    /// The two registers of `a` (aligned loads: `V` is 32-byte aligned).
    ///
    /// # Safety
    /// The CPU has AVX (the caller holds an [`super::Avx`]).
    #[inline(always)]
    pub(super) unsafe fn load(a: &V) -> (R, R) {
        (
            _mm256_load_pd(a.0.as_ptr()),
            _mm256_load_pd(a.0.as_ptr().add(4)),
        )
    }

    /// The lanes of two registers (aligned stores).
    ///
    /// # Safety
    /// As [`load`].
    #[inline(always)]
    pub(super) unsafe fn store((lo, hi): (R, R)) -> V {
        let mut out = V([0.0; LANES]);
        _mm256_store_pd(out.0.as_mut_ptr(), lo);
        _mm256_store_pd(out.0.as_mut_ptr().add(4), hi);
        out
    }
}

/// `$op` on both registers of `a` and `b`.
#[cfg(target_arch = "x86_64")]
macro_rules! avx2 {
    ($op:ident, $a:expr, $b:expr) => {{
        // SAFETY: a value of `Avx` exists only on a CPU with AVX2 (`Avx::detect`).
        unsafe {
            use std::arch::x86_64::$op;
            let (a, b) = (avx::load(&$a), avx::load(&$b));
            avx::store(($op(a.0, b.0), $op(a.1, b.1)))
        }
    }};
}

#[cfg(target_arch = "x86_64")]
impl Arith for Avx {
    #[inline(always)]
    fn add(self, a: V, b: V) -> V {
        avx2!(_mm256_add_pd, a, b)
    }
    #[inline(always)]
    fn sub(self, a: V, b: V) -> V {
        avx2!(_mm256_sub_pd, a, b)
    }
    #[inline(always)]
    fn mul(self, a: V, b: V) -> V {
        avx2!(_mm256_mul_pd, a, b)
    }
    #[inline(always)]
    fn div(self, a: V, b: V) -> V {
        avx2!(_mm256_div_pd, a, b)
    }
    #[inline(always)]
    fn sqrt(self, a: V) -> V {
        // SAFETY: as in `avx2!`.
        unsafe {
            use std::arch::x86_64::_mm256_sqrt_pd;
            let a = avx::load(&a);
            avx::store((_mm256_sqrt_pd(a.0), _mm256_sqrt_pd(a.1)))
        }
    }
    #[inline(always)]
    fn neg(self, a: V) -> V {
        avx2!(_mm256_xor_pd, a, V([-0.0; LANES]))
    }
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::Avx;

    /// The AVX path only changes speed (the bit tests pass on either path), so nothing
    /// else would notice if the lanes stopped taking it on a CPU that has AVX2.
    #[test]
    fn the_avx_token_exists_exactly_where_the_cpu_has_avx2() {
        assert_eq!(
            Avx::detect().is_some(),
            std::arch::is_x86_feature_detected!("avx2")
        );
    }
}
