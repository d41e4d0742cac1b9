//! The run-time choice of vector instructions (sweeps run on nodes that may differ from the build
//! machine), and the macro that compiles one body for each.

/// `isa_dispatch!(isa, body::<generics>(args) : [G: Bound, ...] (arg: Type, ...) -> R)` calls the
/// `#[inline(always)]` function `body` compiled for the run-time instruction set `isa`
/// (AVX-512, AVX2 or the baseline): it defines the two `#[target_feature]` copies in place and
/// picks one. Every copy is the same code, so results are bit-identical (Rust never contracts
/// a·b + c into an FMA on its own).
macro_rules! isa_dispatch {
    ($isa:expr, $body:ident [$($g:ident : $b:path),*] ($($a:ident : $t:ty),*) -> $r:ty) => {{
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx512f,avx512dq,avx2,avx")]
        #[allow(clippy::too_many_arguments)]
        unsafe fn avx512<$($g: $b),*>($($a: $t),*) -> $r {
            $body($($a),*)
        }
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,avx")]
        #[allow(clippy::too_many_arguments)]
        unsafe fn avx2<$($g: $b),*>($($a: $t),*) -> $r {
            $body($($a),*)
        }
        match $isa {
            // SAFETY: an `Isa` other than Baseline only comes from `Isa::detect` or a checked
            // `Isa::available`: the CPU has its features.
            #[cfg(target_arch = "x86_64")]
            $crate::kernel::isa::Isa::Avx512 => unsafe { avx512($($a),*) },
            #[cfg(target_arch = "x86_64")]
            $crate::kernel::isa::Isa::Avx2 => unsafe { avx2($($a),*) },
            _ => $body($($a),*),
        }
    }};
}

/// As [`isa_dispatch!`] for a body whose last generic parameter is `const FMA: bool`: the AVX-512
/// and AVX2 copies are compiled with `fma` and called with `FMA = true` (they use `f64::mul_add`,
/// one instruction there, bit-identical on both); the baseline is called with `FMA = false`.
macro_rules! isa_dispatch_fma {
    ($isa:expr, $body:ident [$($g:ident : $b:path),*] ($($a:ident : $t:ty),*) -> $r:ty) => {{
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx512f,avx512dq,avx2,avx,fma")]
        #[allow(clippy::too_many_arguments)]
        unsafe fn avx512<$($g: $b),*>($($a: $t),*) -> $r {
            $body::<$($g,)* true>($($a),*)
        }
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,avx,fma")]
        #[allow(clippy::too_many_arguments)]
        unsafe fn avx2<$($g: $b),*>($($a: $t),*) -> $r {
            $body::<$($g,)* true>($($a),*)
        }
        match $isa {
            // SAFETY: an `Isa` other than Baseline only comes from `Isa::detect` or a checked
            // `Isa::available`: the CPU has its features (FMA included).
            #[cfg(target_arch = "x86_64")]
            $crate::kernel::isa::Isa::Avx512 => unsafe { avx512($($a),*) },
            #[cfg(target_arch = "x86_64")]
            $crate::kernel::isa::Isa::Avx2 => unsafe { avx2($($a),*) },
            _ => $body::<$($g,)* false>($($a),*),
        }
    }};
}

/// As [`isa_dispatch_fma!`] for a body whose last two generic parameters are
/// `const FMA: bool, const WIDE: bool`: `WIDE` is true on AVX-512 only (the 2-D step's one-pass
/// form, `kernel/step.rs`, which gives the same bits as the two-pass form).
macro_rules! isa_dispatch_fma_wide {
    ($isa:expr, $body:ident [$($g:ident : $b:path),*] ($($a:ident : $t:ty),*) -> $r:ty) => {{
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx512f,avx512dq,avx2,avx,fma")]
        #[allow(clippy::too_many_arguments)]
        unsafe fn avx512<$($g: $b),*>($($a: $t),*) -> $r {
            $body::<$($g,)* true, true>($($a),*)
        }
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,avx,fma")]
        #[allow(clippy::too_many_arguments)]
        unsafe fn avx2<$($g: $b),*>($($a: $t),*) -> $r {
            $body::<$($g,)* true, false>($($a),*)
        }
        match $isa {
            // SAFETY: as in `isa_dispatch_fma!`.
            #[cfg(target_arch = "x86_64")]
            $crate::kernel::isa::Isa::Avx512 => unsafe { avx512($($a),*) },
            #[cfg(target_arch = "x86_64")]
            $crate::kernel::isa::Isa::Avx2 => unsafe { avx2($($a),*) },
            _ => $body::<$($g,)* false, false>($($a),*),
        }
    }};
}

/// The instruction set of the kernels, chosen at run time (sweeps run on nodes that may
/// differ from the build machine).
///
/// The plain kernels ([`isa_dispatch!`]) give bit-identical results on every variant: the code is
/// the same and Rust never contracts a·b + c into an FMA on its own. The fused 2-D step
/// ([`isa_dispatch_fma!`], `kernel/step.rs`) uses explicit fused multiply-adds and a Newton
/// reciprocal square root on AVX2 (with FMA) and AVX-512, which give bit-identical results to each
/// other; the baseline has no FMA and runs the square-root-and-divide step, which agrees with
/// them to round-off but not bit for bit: its name says so (`baseline-nofma`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    /// AVX-512 (F and DQ).
    Avx512,
    /// AVX2 with FMA (every AVX2 CPU has FMA; both are required).
    Avx2,
    /// Baseline x86-64 (SSE2), or any other architecture: no FMA, so the fused step differs from
    /// the AVX2/AVX-512 one at round-off.
    Baseline,
}

impl Isa {
    /// The best set this CPU has.
    pub fn detect() -> Isa {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx512f")
                && std::is_x86_feature_detected!("avx512dq")
                && std::is_x86_feature_detected!("fma")
            {
                return Isa::Avx512;
            }
            if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
                return Isa::Avx2;
            }
        }
        Isa::Baseline
    }
    /// Whether this CPU can run `self`.
    pub fn available(self) -> bool {
        match self {
            Isa::Baseline => true,
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => {
                std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
            }
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => {
                std::is_x86_feature_detected!("avx512f")
                    && std::is_x86_feature_detected!("avx512dq")
                    && std::is_x86_feature_detected!("fma")
            }
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }
    /// The name the summary reports (`isa`).
    pub fn name(self) -> &'static str {
        match self {
            Isa::Avx512 => "avx512",
            Isa::Avx2 => "avx2",
            Isa::Baseline => "baseline-nofma",
        }
    }
}
